//! Initial values propagate along a chain of connections until they settle: four instances of
//! the foreign fixture Conditioner (tests/foreign-fmu), each one's `der_y = (u - y) / T`
//! (computed from its input whenever it is read, y = 0 at the start) driving the next one's
//! input. The first value reaches the fourth instance only after three passes of the
//! initialisation's transfers, so a master that stops propagating too early starts the fourth
//! from a wrong input.

mod common;

use common::{ROOT, packed_fmus_exist, scratch};
use cosim::Simulation;
use std::path::Path;

fn chain_ssd(dir: &Path) -> std::path::PathBuf {
    let fmu = format!("{ROOT}/target/fixtures/Conditioner.fmu");
    assert!(
        Path::new(&fmu).exists(),
        "run `cargo xtask package` first (it packs the fixture)"
    );
    let component = |name: &str, binding: &str| {
        format!(
            r#"      <ssd:Component name="{name}" source="{fmu}">
        <ssd:Connectors>
          <ssd:Connector name="u" kind="input"><ssc:Real unit="rad"/></ssd:Connector>
          <ssd:Connector name="der_y" kind="output"><ssc:Real unit="rad/s"/></ssd:Connector>
        </ssd:Connectors>{binding}
      </ssd:Component>
"#
        )
    };
    let start = r#"
        <ssd:ParameterBindings><ssd:ParameterBinding><ssd:ParameterValues>
          <ssv:ParameterSet version="1.0" name="start"><ssv:Parameters>
            <ssv:Parameter name="u"><ssv:Real value="0.1"/></ssv:Parameter>
          </ssv:Parameters></ssv:ParameterSet>
        </ssd:ParameterValues></ssd:ParameterBinding></ssd:ParameterBindings>"#;
    let mut elements = component("c1", start);
    for name in ["c2", "c3", "c4"] {
        elements += &component(name, "");
    }
    let connection = |from: &str, to: &str| {
        format!(
            r#"      <ssd:Connection startElement="{from}" startConnector="der_y" endElement="{to}" endConnector="u"/>
"#
        )
    };
    let connections = connection("c1", "c2") + &connection("c2", "c3") + &connection("c3", "c4");
    let text = format!(
        r#"<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription version="1.0" name="chain"
    xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription"
    xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon"
    xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues">
  <ssd:System name="chain">
    <ssd:Elements>
{elements}    </ssd:Elements>
    <ssd:Connections>
{connections}    </ssd:Connections>
  </ssd:System>
</ssd:SystemStructureDescription>
"#
    );
    let path = dir.join("SystemStructure.ssd");
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn initial_values_settle_along_a_chain_of_three_connections() {
    packed_fmus_exist();
    let dir = scratch("initialization", "chain");
    let ssd = chain_ssd(&dir);
    for jacobi in [true, false] {
        let mut simulation = Simulation::load(&ssd)
            .unwrap()
            .stop(0.2)
            .record(&["c1.u", "c2.u", "c3.u", "c4.u"])
            .unwrap();
        if jacobi {
            simulation = simulation.algorithm(cosim::execution::Algorithm::Jacobi);
        }
        let run = simulation.run(&mut []).unwrap();
        assert!(run.failure.is_none(), "{:?}", run.failure);
        let first = &run.recording.rows[0];
        // T = 2 s, y = 0: each instance passes on half its input.
        assert_eq!(&first[1..], &[0.1, 0.05, 0.025, 0.0125], "Jacobi: {jacobi}");
    }
}
