//! The master's algorithms and transfers against what they must compute, bit for bit: a
//! Gauss-Seidel run equals a plain loop written here on the FMUs themselves (and differs from
//! Jacobi), and a connection with a linear transformation writes factor * source + offset.

mod common;

use common::{ROOT, packed_fmus_exist, scratch};
use cosim::Simulation;
use cosim::execution::Algorithm;
use cosim::slave::{LoadedFmu, Slave, Value};
use std::path::Path;

const A1_1: &str = "experiments/a1-1/SystemStructure.ssd";

/// A1-1's connections: (source, output, target, input).
const CONNECTIONS: [(&str, &str, &str, &str); 5] = [
    ("rcs", "delta_c", "gear", "delta_c"),
    ("gear", "delta", "ship", "delta"),
    ("gear", "delta", "rcs", "delta"),
    ("ship", "psi", "rcs", "psi"),
    ("ship", "r", "rcs", "r"),
];

/// A1-1's system with its FMU paths made absolute, written into `dir` after `edit`.
fn a1_1_with(dir: &Path, edit: impl Fn(String) -> String) -> std::path::PathBuf {
    let text = std::fs::read_to_string(Path::new(ROOT).join(A1_1)).unwrap();
    let text = text.replace("../../target/fmu/", &format!("{ROOT}/target/fmu/"));
    let path = dir.join("SystemStructure.ssd");
    std::fs::write(&path, edit(text)).unwrap();
    path
}

#[test]
fn a_transformed_connection_writes_factor_times_source_plus_offset() {
    packed_fmus_exist();
    let dir = scratch("algorithms", "transformation");
    let (factor, offset) = (0.5, 0.002);
    let ssd = a1_1_with(&dir, |text| {
        text.replace(
            r#"<ssd:Connection startElement="gear" startConnector="delta" endElement="ship" endConnector="delta"/>"#,
            &format!(
                r#"<ssd:Connection startElement="gear" startConnector="delta" endElement="ship" endConnector="delta"><ssc:LinearTransformation factor="{factor}" offset="{offset}"/></ssd:Connection>"#
            ),
        )
    });
    let mut checked = 0;
    for jacobi in [true, false] {
        let mut simulation = Simulation::load(&ssd)
            .unwrap()
            .stop(30.0)
            .record(&["gear.delta", "ship.delta"])
            .unwrap();
        if jacobi {
            simulation = simulation.algorithm(Algorithm::Jacobi);
        }
        let run = simulation.run(&mut []).unwrap();
        assert!(run.failure.is_none(), "{:?}", run.failure);
        let mut moved = false;
        for row in &run.recording.rows {
            let (t, gear, ship) = (row[0], row[1], row[2]);
            assert_eq!(
                ship.to_bits(),
                (factor * gear + offset).to_bits(),
                "t = {t} s (Jacobi: {jacobi}): ship.delta {ship}, gear.delta {gear}"
            );
            moved |= gear.abs() > 0.01;
            checked += 1;
        }
        assert!(moved, "the rudder moves during the course change");
    }
    assert_eq!(checked, 2 * 301);
}

/// The three FMUs of A1-1, instantiated and stepped by hand.
struct PlainLoop {
    // Instances before the FMUs that own their unpacked folders: dropped first.
    slaves: Vec<Slave>,
    _fmus: Vec<LoadedFmu>,
}

impl PlainLoop {
    fn new() -> Self {
        let mut slaves = Vec::new();
        let mut fmus = Vec::new();
        for (name, file) in [
            ("rcs", "RcsController"),
            ("gear", "SteeringGear"),
            ("ship", "Mariner"),
        ] {
            let fmu =
                LoadedFmu::load(&Path::new(ROOT).join(format!("target/fmu/{file}.fmu"))).unwrap();
            slaves.push(fmu.instantiate(name).unwrap());
            fmus.push(fmu);
        }
        PlainLoop {
            slaves,
            _fmus: fmus,
        }
    }

    fn index(&self, name: &str) -> usize {
        self.slaves.iter().position(|s| s.name() == name).unwrap()
    }

    fn get(&mut self, name: &str, variable: &str) -> f64 {
        let slave = self.index(name);
        let variable = self.slaves[slave].variable(variable).unwrap().clone();
        self.slaves[slave].get(&variable).unwrap().as_f64()
    }

    fn set(&mut self, name: &str, variable: &str, value: f64) {
        let slave = self.index(name);
        let variable = self.slaves[slave].variable(variable).unwrap().clone();
        self.slaves[slave]
            .set(&variable, &Value::Real(value))
            .unwrap();
    }

    /// Every input from the outputs of this instant: all read before any is written.
    fn transfer_all(&mut self) {
        let values: Vec<f64> = CONNECTIONS
            .iter()
            .map(|(from, output, _, _)| self.get(from, output))
            .collect();
        for ((_, _, to, input), value) in CONNECTIONS.iter().zip(values) {
            self.set(to, input, value);
        }
    }

    /// The inputs of `target` from its sources as they are now.
    fn transfer_into(&mut self, target: &str) {
        for (from, output, to, input) in CONNECTIONS {
            if to == target {
                let value = self.get(from, output);
                self.set(to, input, value);
            }
        }
    }

    /// Gauss-Seidel in `order` with h = 0.1 s to `stop`; ship.psi at every point.
    fn run(&mut self, order: &[&str], stop: f64) -> Vec<f64> {
        for slave in &mut self.slaves {
            slave.setup_experiment(0.0, Some(stop)).unwrap();
        }
        self.set("rcs", "psi_d", 0.5235987755982988);
        for slave in &mut self.slaves {
            slave.enter_initialization_mode().unwrap();
        }
        // Enough passes for the initial values to settle along the connections.
        for _ in 0..=self.slaves.len() {
            self.transfer_all();
        }
        for slave in &mut self.slaves {
            slave.exit_initialization_mode().unwrap();
        }
        self.transfer_all();
        let steps = (stop * 10.0).round() as u64;
        let mut psi = vec![self.get("ship", "psi")];
        for n in 0..steps {
            // The communication points n / 10 s, as the master counts them.
            let (time, next) = (n as f64 / 10.0, (n + 1) as f64 / 10.0);
            for name in order {
                self.transfer_into(name);
                let slave = self.index(name);
                self.slaves[slave].set_time(time);
                self.slaves[slave].do_step(next - time).unwrap();
            }
            self.transfer_all();
            psi.push(self.get("ship", "psi"));
        }
        psi
    }
}

#[test]
fn gauss_seidel_is_the_plain_loop_and_not_jacobi() {
    packed_fmus_exist();
    let stop = 60.0;
    let heading = |algorithm: Option<Algorithm>| {
        let mut simulation = Simulation::load(Path::new(ROOT).join(A1_1))
            .unwrap()
            .stop(stop)
            .record(&["ship.psi"])
            .unwrap();
        if let Some(algorithm) = algorithm {
            simulation = simulation.algorithm(algorithm);
        }
        let order: Vec<String> = match simulation.execution().algorithm() {
            Algorithm::GaussSeidel(order) => order
                .iter()
                .map(|&i| simulation.execution().slave_names()[i].clone())
                .collect(),
            Algorithm::Jacobi => Vec::new(),
        };
        let run = simulation.run(&mut []).unwrap();
        assert!(run.failure.is_none(), "{:?}", run.failure);
        let psi: Vec<f64> = run.recording.rows.iter().map(|row| row[1]).collect();
        (order, psi)
    };
    let (order, gauss_seidel) = heading(None);
    // The connection graph puts the controller first, then the gear, then the ship.
    assert_eq!(order, ["rcs", "gear", "ship"]);
    let order: Vec<&str> = order.iter().map(String::as_str).collect();
    let plain = PlainLoop::new().run(&order, stop);
    assert_eq!(gauss_seidel.len(), 601);
    assert_eq!(plain.len(), gauss_seidel.len());
    for (n, (engine, by_hand)) in gauss_seidel.iter().zip(&plain).enumerate() {
        assert_eq!(
            engine.to_bits(),
            by_hand.to_bits(),
            "t = {} s: the engine's Gauss-Seidel {engine}, the plain loop {by_hand}",
            n as f64 / 10.0
        );
    }
    let (_, jacobi) = heading(Some(Algorithm::Jacobi));
    let differing = jacobi
        .iter()
        .zip(&gauss_seidel)
        .filter(|(j, g)| j.to_bits() != g.to_bits())
        .count();
    assert!(
        differing > 100,
        "Jacobi and Gauss-Seidel differ at only {differing} of 601 points"
    );
}
