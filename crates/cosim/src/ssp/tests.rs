//! Tests of reading and validating system structures.

use super::archive::TempDir;
use super::reader::parse_xs_double;
use super::uri::resolve_uri;
use super::xml::{LineIndex, parse_xml};
use super::*;
use crate::schedule::execution_order;
use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

const FMUS: [&str; 3] = [
    "resources/RcsController.fmu",
    "resources/SteeringGear.fmu",
    "resources/Mariner Ship.fmu",
];

fn fixture(name: &str) -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/ssp")
        .join(name);
    fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// Where `needle` first occurs in `text`.
fn pos_of(text: &str, needle: &str) -> Position {
    let offset = text
        .find(needle)
        .unwrap_or_else(|| panic!("{needle:?} not in the text"));
    LineIndex::new(text).position(offset)
}

/// `text` with `old` (which must occur exactly once) replaced by `new`.
fn edit(text: &str, old: &str, new: &str) -> String {
    assert_eq!(text.matches(old).count(), 1, "{old:?} must occur once");
    text.replace(old, new)
}

/// A folder holding `ssd` as ship.ssd, the fixture's .ssv and placeholder FMUs (validation
/// only checks that the files exist).
fn workspace(ssd: &str, fmus: &[&str]) -> TempDir {
    let dir = TempDir::create(Path::new("test")).unwrap();
    fs::write(dir.path().join("ship.ssd"), ssd).unwrap();
    fs::write(dir.path().join("ship_trim.ssv"), fixture("ship_trim.ssv")).unwrap();
    for fmu in fmus {
        let path = dir.path().join(fmu);
        fs::create_dir_all(path.parent().unwrap()).unwrap();
        fs::write(path, b"placeholder").unwrap();
    }
    dir
}

fn load(ssd: &str) -> (TempDir, SystemStructure) {
    let dir = workspace(ssd, &FMUS);
    let structure = SystemStructure::from_path(dir.path().join("ship.ssd")).unwrap();
    (dir, structure)
}

fn load_error(ssd: &str) -> (TempDir, SspError) {
    let dir = workspace(ssd, &FMUS);
    let error = SystemStructure::from_path(dir.path().join("ship.ssd")).unwrap_err();
    (dir, error)
}

fn validation_errors(ssd: &str) -> (TempDir, Vec<ValidationError>) {
    let (dir, structure) = load(ssd);
    let errors = structure.validate().unwrap_err().0;
    (dir, errors)
}

fn real(name: &str, kind: ConnectorKind, unit: &str, position: Position) -> Connector {
    Connector {
        name: name.to_string(),
        kind,
        value_type: Some(ConnectorType::Real),
        unit: Some(unit.to_string()),
        position,
    }
}

#[test]
fn a_sound_ssd_parses_to_the_expected_structure() {
    let text = fixture("ship.ssd");
    let (dir, ssd) = load(&text);
    assert_eq!(ssd.name, "ShipSteering");
    assert_eq!(ssd.version.as_deref(), Some("1.0"));
    assert_eq!(
        ssd.default_experiment,
        Some(DefaultExperiment {
            start_time: 0.0,
            stop_time: Some(300.0)
        })
    );
    assert_eq!(ssd.base_dir, dir.path());
    assert_eq!(ssd.ssd_file, dir.path().join("ship.ssd"));
    assert!(!ssd.is_unpacked_archive());

    let system = &ssd.system;
    assert_eq!(system.name, "SteeringLoop");
    assert_eq!(
        system.connectors,
        vec![
            real(
                "psi_d",
                ConnectorKind::Input,
                "rad",
                pos_of(&text, r#"<ssd:Connector name="psi_d" kind="input">"#)
            ),
            real(
                "heading",
                ConnectorKind::Output,
                "rad",
                pos_of(&text, r#"<ssd:Connector name="heading""#)
            ),
        ]
    );
    assert_eq!(system.connectors[0].position.column, 7);

    let names: Vec<&str> = system.components.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(names, ["rcs", "gear", "ship"]);
    let gear = system.component("gear").unwrap();
    assert_eq!(gear.source, "resources/SteeringGear.fmu");
    assert_eq!(gear.kind, FMU_MIME_TYPE);
    assert_eq!(
        gear.position,
        pos_of(&text, r#"<ssd:Component name="gear""#)
    );
    let relay = system.connector(Some("gear"), "relay_state").unwrap();
    assert_eq!(relay.value_type, Some(ConnectorType::Integer));
    assert_eq!(relay.unit, None);
    let f1 = system.connector(Some("gear"), "f1").unwrap();
    assert_eq!((f1.kind, f1.value_type), (ConnectorKind::Parameter, None));
    let ship = system.component("ship").unwrap();
    assert_eq!(
        ssd.component_file(ship).unwrap(),
        dir.path().join("resources/Mariner Ship.fmu")
    );

    assert_eq!(system.connections.len(), 6);
    assert_eq!(
        system.connections[0],
        Connection {
            start_element: None,
            start_connector: "psi_d".into(),
            end_element: Some("rcs".into()),
            end_connector: "psi_d".into(),
            linear_transformation: None,
            position: pos_of(&text, r#"<ssd:Connection startConnector="psi_d""#),
        }
    );
    assert_eq!(
        system.connections[5].linear_transformation,
        Some(LinearTransformation {
            factor: 57.29577951308232,
            offset: 0.0
        })
    );

    let gear_binding = &gear.parameter_bindings[0];
    assert_eq!(gear_binding.source, None);
    assert_eq!(gear_binding.prefix, "");
    assert_eq!(gear_binding.values_file, dir.path().join("ship.ssd"));
    assert_eq!(
        gear_binding.values,
        vec![
            ParameterValue {
                name: "K1".into(),
                value: Value::Real(0.0698131700797732),
                position: pos_of(&text, r#"<ssv:Parameter name="K1">"#),
            },
            ParameterValue {
                name: "relay_convention".into(),
                value: Value::Integer(2),
                position: pos_of(&text, r#"<ssv:Parameter name="relay_convention">"#),
            },
            ParameterValue {
                name: "f1".into(),
                value: Value::Real(1.0),
                position: pos_of(&text, r#"<ssv:Parameter name="f1">"#),
            },
        ]
    );
    assert_eq!(
        ship.parameter_bindings[0].values[1].value,
        Value::Boolean(false)
    );

    // The external .ssv, bound at system level.
    let ssv = fixture("ship_trim.ssv");
    let trim = &system.parameter_bindings[0];
    assert_eq!(trim.source.as_deref(), Some("ship_trim.ssv"));
    assert_eq!(trim.prefix, "ship.");
    assert_eq!(trim.values_file, dir.path().join("ship_trim.ssv"));
    assert_eq!(
        trim.values,
        vec![
            ParameterValue {
                name: "U0".into(),
                value: Value::Real(7.7),
                position: pos_of(&ssv, r#"<ssv:Parameter name="U0">"#),
            },
            ParameterValue {
                name: "psi_start".into(),
                value: Value::Real(0.15),
                position: pos_of(&ssv, r#"<ssv:Parameter name="psi_start">"#),
            },
            ParameterValue {
                name: "label".into(),
                value: Value::String("trial & error".into()),
                position: pos_of(&ssv, r#"<ssv:Parameter name="label">"#),
            },
        ]
    );

    assert_eq!(ssd.validate(), Ok(()));
}

#[test]
fn connections_flow_by_connector_kind_whichever_end_is_first() {
    let (_dir, ssd) = load(&fixture("ship.ssd"));
    let system = &ssd.system;
    // Written rcs.r -> ship.r, but rcs.r is the input.
    let flow = system.flow(&system.connections[4]).unwrap();
    assert_eq!(flow.from.to_string(), "ship.r");
    assert_eq!(flow.to.to_string(), "rcs.r");
    let inward = system.flow(&system.connections[0]).unwrap();
    assert_eq!(inward.from.to_string(), "system connector psi_d");
    assert_eq!(inward.to.to_string(), "rcs.psi_d");
    let outward = system.flow(&system.connections[5]).unwrap();
    assert_eq!(outward.to.element, None);
}

#[test]
fn the_loop_is_cut_at_the_component_declared_first() {
    let (_dir, ssd) = load(&fixture("ship.ssd"));
    let order = execution_order(&ssd.system);
    assert_eq!(order.names(&ssd.system), ["rcs", "gear", "ship"]);
    // ship.psi -> rcs.psi and ship.r -> rcs.r carry the previous step's values.
    assert_eq!(order.delayed_connections, [3, 4]);
}

#[test]
fn system_bindings_override_component_bindings() {
    let text = fixture("ship.ssd");
    let (dir, ssd) = load(&text);
    let ship = ssd.system.parameters_for("ship");
    let names: Vec<&str> = ship.iter().map(|p| p.name.as_str()).collect();
    assert_eq!(names, ["U0", "internal_rudder", "psi_start", "label"]);
    assert_eq!(ship[0].value, &Value::Real(7.7));
    assert_eq!(ship[0].file, dir.path().join("ship_trim.ssv"));
    assert_eq!(ship[1].file, dir.path().join("ship.ssd"));
    let gear = ssd.system.parameters_for("gear");
    assert_eq!(gear.len(), 3);
    assert!(ssd.system.parameters_for("nobody").is_empty());
}

#[test]
fn unknown_elements_are_skipped() {
    let text = edit(
        &fixture("ship.ssd"),
        "    </ssd:Elements>",
        "      <vendor:Group><ssd:Component name=\"ghost\" source=\"ghost.fmu\"/></vendor:Group>\n\
         \x20   </ssd:Elements>",
    );
    let (_dir, ssd) = load(&text);
    assert_eq!(ssd.system.components.len(), 3);
    assert_eq!(ssd.validate(), Ok(()));
}

#[test]
fn truncated_xml_is_reported_where_it_ends() {
    let text = fixture("ship.ssd");
    // Cut inside a tag: reported at the tag.
    let cut = text
        .find(r#"startConnector="delta" endElement="ship""#)
        .unwrap();
    let (_dir, error) = load_error(&text[..cut]);
    let tag = pos_of(&text, r#"<ssd:Connection startElement="gear""#);
    match error {
        SspError::Xml { position, .. } => assert_eq!(position, tag),
        other => panic!("{other}"),
    }
    // Cut between elements: reported at the end, naming the innermost open element.
    let cut = text
        .find("      <ssd:Connection startElement=\"gear\"")
        .unwrap();
    let (_dir, error) = load_error(&text[..cut]);
    let end = LineIndex::new(&text[..cut]).position(cut);
    match &error {
        SspError::Xml {
            position, message, ..
        } => {
            assert_eq!(*position, end);
            assert!(message.contains("<ssd:Connections>"), "{message}");
        }
        other => panic!("{other}"),
    }
    assert!(error.to_string().contains("ship.ssd, line "), "{error}");
}

#[test]
fn an_unknown_component_is_named_with_its_line() {
    let text = edit(
        &fixture("ship.ssd"),
        r#"endElement="ship" endConnector="delta""#,
        r#"endElement="shipp" endConnector="delta""#,
    );
    let (dir, errors) = validation_errors(&text);
    assert_eq!(
        errors,
        [ValidationError::UnknownComponent {
            file: dir.path().join("ship.ssd"),
            position: pos_of(&text, r#"<ssd:Connection startElement="gear""#),
            name: "shipp".into(),
        }]
    );
    let message = errors[0].to_string();
    assert!(message.contains("ship.ssd, line "), "{message}");
}

#[test]
fn an_unknown_connector_is_named_with_its_line() {
    let text = edit(
        &fixture("ship.ssd"),
        r#"endElement="ship" endConnector="delta""#,
        r#"endElement="ship" endConnector="deltaa""#,
    );
    let (dir, errors) = validation_errors(&text);
    assert_eq!(
        errors,
        [ValidationError::UnknownConnector {
            file: dir.path().join("ship.ssd"),
            position: pos_of(&text, r#"<ssd:Connection startElement="gear""#),
            owner: "component \"ship\"".into(),
            connector: "deltaa".into(),
        }]
    );
}

#[test]
fn a_connection_between_different_types_is_refused() {
    let text = edit(
        &fixture("ship.ssd"),
        r#"<ssd:Connector name="delta" kind="input"><ssc:Real unit="rad"/>"#,
        r#"<ssd:Connector name="delta" kind="input"><ssc:Integer/>"#,
    );
    let (dir, errors) = validation_errors(&text);
    assert_eq!(
        errors,
        [ValidationError::TypeMismatch {
            file: dir.path().join("ship.ssd"),
            position: pos_of(&text, r#"<ssd:Connection startElement="gear""#),
            start: "gear.delta".into(),
            start_type: ConnectorType::Real,
            end: "ship.delta".into(),
            end_type: ConnectorType::Integer,
        }]
    );
}

#[test]
fn an_output_driving_an_output_is_a_causality_mismatch() {
    let text = edit(
        &fixture("ship.ssd"),
        r#"startElement="ship" startConnector="psi" endElement="rcs" endConnector="psi""#,
        r#"startElement="ship" startConnector="psi" endElement="gear" endConnector="delta""#,
    );
    let (_dir, errors) = validation_errors(&text);
    match errors.as_slice() {
        [
            ValidationError::CausalityMismatch {
                position,
                start,
                start_kind,
                end,
                end_kind,
                ..
            },
        ] => {
            assert_eq!(
                *position,
                pos_of(
                    &text,
                    r#"<ssd:Connection startElement="ship" startConnector="psi" endElement="gear""#
                )
            );
            assert_eq!(
                (start.as_str(), *start_kind),
                ("ship.psi", ConnectorKind::Output)
            );
            assert_eq!(
                (end.as_str(), *end_kind),
                ("gear.delta", ConnectorKind::Output)
            );
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn a_system_input_must_meet_a_component_input() {
    let text = edit(
        &fixture("ship.ssd"),
        r#"<ssd:Connection startConnector="psi_d" endElement="rcs" endConnector="psi_d"/>"#,
        r#"<ssd:Connection startConnector="psi_d" endElement="rcs" endConnector="delta_c"/>"#,
    );
    let (_dir, errors) = validation_errors(&text);
    assert!(
        matches!(
            errors.as_slice(),
            [ValidationError::CausalityMismatch { rule, .. }] if rule.contains("same kind")
        ),
        "{errors:?}"
    );
}

#[test]
fn an_input_driven_twice_is_refused() {
    let extra = r#"<ssd:Connection startElement="rcs" startConnector="delta_c" endElement="ship" endConnector="delta"/>"#;
    let text = edit(
        &fixture("ship.ssd"),
        "    </ssd:Connections>",
        &format!("      {extra}\n    </ssd:Connections>"),
    );
    let (dir, errors) = validation_errors(&text);
    assert_eq!(
        errors,
        [ValidationError::DrivenTwice {
            file: dir.path().join("ship.ssd"),
            position: pos_of(&text, extra),
            target: "ship.delta".into(),
            first: pos_of(&text, r#"<ssd:Connection startElement="gear""#),
        }]
    );
}

#[test]
fn a_missing_fmu_is_reported_at_its_component() {
    let text = fixture("ship.ssd");
    let dir = workspace(&text, &[FMUS[0], FMUS[2]]);
    let ssd = SystemStructure::from_path(dir.path().join("ship.ssd")).unwrap();
    let errors = ssd.validate().unwrap_err();
    assert_eq!(
        errors.0,
        [ValidationError::MissingFmu {
            file: dir.path().join("ship.ssd"),
            position: pos_of(&text, r#"<ssd:Component name="gear""#),
            component: "gear".into(),
            path: dir.path().join("resources/SteeringGear.fmu"),
        }]
    );
    assert!(errors.to_string().contains("SteeringGear.fmu"));
}

#[test]
fn duplicate_components_and_connectors_are_refused() {
    let duplicate = r#"<ssd:Component name="gear" source="resources/SteeringGear.fmu"/>"#;
    let text = edit(
        &fixture("ship.ssd"),
        "    </ssd:Elements>",
        &format!("      {duplicate}\n    </ssd:Elements>"),
    );
    let rcs_output =
        r#"<ssd:Connector name="delta_c" kind="output"><ssc:Real unit="rad"/></ssd:Connector>"#;
    let second_psi = r#"<ssd:Connector name="psi" kind="input"/>"#;
    let text = edit(&text, rcs_output, &format!("{rcs_output}{second_psi}"));
    let (_dir, errors) = validation_errors(&text);
    assert_eq!(errors.len(), 2, "{errors:?}");
    match &errors[0] {
        ValidationError::DuplicateConnector {
            owner,
            name,
            position,
            first,
            ..
        } => {
            assert_eq!(
                (owner.as_str(), name.as_str()),
                ("component \"rcs\"", "psi")
            );
            assert_eq!(*position, pos_of(&text, second_psi));
            assert_eq!(
                *first,
                pos_of(&text, r#"<ssd:Connector name="psi" kind="input"><ssc"#)
            );
        }
        other => panic!("{other:?}"),
    }
    match &errors[1] {
        ValidationError::DuplicateComponent {
            position, first, ..
        } => {
            assert_eq!(*position, pos_of(&text, duplicate));
            assert_eq!(*first, pos_of(&text, r#"<ssd:Component name="gear""#));
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn a_bad_number_in_a_parameter_value_names_the_attribute() {
    let text = edit(
        &fixture("ship.ssd"),
        r#"value="0.0698131700797732""#,
        r#"value="4 deg/s""#,
    );
    let (dir, error) = load_error(&text);
    match &error {
        SspError::InvalidValue {
            file,
            position,
            element,
            attribute,
            value,
            ..
        } => {
            assert_eq!(*file, dir.path().join("ship.ssd"));
            assert_eq!(*position, pos_of(&text, r#"value="4 deg/s""#));
            assert_eq!((element.as_str(), *attribute), ("ssv:Real", "value"));
            assert_eq!(value, "4 deg/s");
        }
        other => panic!("{other}"),
    }
    let message = error.to_string();
    assert!(message.contains("\"4 deg/s\" is not a number"), "{message}");

    for (old, new) in [
        (
            r#"<ssv:Integer value="2"/>"#,
            r#"<ssv:Integer value="2.5"/>"#,
        ),
        (
            r#"<ssv:Boolean value="false"/>"#,
            r#"<ssv:Boolean value="no"/>"#,
        ),
        (r#"stopTime="300""#, r#"stopTime="5 min""#),
    ] {
        let text = edit(&fixture("ship.ssd"), old, new);
        let (_dir, error) = load_error(&text);
        let expected = pos_of(&text, &new[new.find("value").unwrap_or(0)..]);
        match error {
            SspError::InvalidValue { position, .. } => {
                assert_eq!(position.line, expected.line, "{new}")
            }
            other => panic!("{new}: {other}"),
        }
    }
}

#[test]
fn a_bad_number_in_an_external_ssv_names_the_ssv() {
    let text = fixture("ship.ssd");
    let dir = workspace(&text, &FMUS);
    let ssv = edit(
        &fixture("ship_trim.ssv"),
        r#"value="7.7""#,
        r#"value="7,7""#,
    );
    fs::write(dir.path().join("ship_trim.ssv"), &ssv).unwrap();
    let error = SystemStructure::from_path(dir.path().join("ship.ssd")).unwrap_err();
    match error {
        SspError::InvalidValue { file, position, .. } => {
            assert_eq!(file, dir.path().join("ship_trim.ssv"));
            assert_eq!(position, pos_of(&ssv, r#"value="7,7""#));
        }
        other => panic!("{other}"),
    }
}

#[test]
fn a_missing_ssv_is_reported_at_its_binding() {
    let text = edit(
        &fixture("ship.ssd"),
        r#"source="ship_trim.ssv""#,
        r#"source="nowhere.ssv""#,
    );
    let (dir, error) = load_error(&text);
    match error {
        SspError::ParameterSource {
            file,
            position,
            path,
            ..
        } => {
            assert_eq!(file, dir.path().join("ship.ssd"));
            assert_eq!(position, pos_of(&text, r#"<ssd:ParameterBinding source="#));
            assert_eq!(path, dir.path().join("nowhere.ssv"));
        }
        other => panic!("{other}"),
    }
}

#[test]
fn structural_errors_name_the_element() {
    let text = edit(
        &fixture("ship.ssd"),
        r#"<ssd:Connection startElement="rcs" startConnector="delta_c" "#,
        r#"<ssd:Connection startElement="rcs" "#,
    );
    let (_dir, error) = load_error(&text);
    match error {
        SspError::MissingAttribute {
            position,
            attribute,
            ..
        } => {
            assert_eq!(attribute, "startConnector");
            assert_eq!(
                position,
                pos_of(&text, r#"<ssd:Connection startElement="rcs""#)
            );
        }
        other => panic!("{other}"),
    }

    let nested = r#"<ssd:System name="inner"/>"#;
    let text = edit(
        &fixture("ship.ssd"),
        "    </ssd:Elements>",
        &format!("      {nested}\n    </ssd:Elements>"),
    );
    let (_dir, error) = load_error(&text);
    assert!(
        matches!(error, SspError::Unsupported { position, .. } if position == pos_of(&text, nested))
    );

    let text = edit(
        &fixture("ship.ssd"),
        r#"kind="output"><ssc:Integer/>"#,
        r#"kind="outgoing"><ssc:Integer/>"#,
    );
    let (_dir, error) = load_error(&text);
    assert!(matches!(error, SspError::InvalidValue { attribute, .. } if attribute == "kind"));

    let error = SystemStructure::from_ssd_str("<ssv:ParameterSet/>", "x.ssd").unwrap_err();
    assert!(matches!(error, SspError::WrongRoot { .. }), "{error}");
    let error = SystemStructure::from_ssd_str(
        "<SystemStructureDescription name='x' version='1.0'/>",
        "x.ssd",
    )
    .unwrap_err();
    assert!(matches!(error, SspError::MissingElement { .. }), "{error}");
}

fn write_zip(path: &Path, entries: &[(&str, &[u8])]) {
    let file = fs::File::create(path).unwrap();
    let mut zip = zip::ZipWriter::new(file);
    let options = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated);
    for (name, content) in entries {
        if name.ends_with('/') {
            zip.add_directory(*name, options).unwrap();
        } else {
            zip.start_file(*name, options).unwrap();
            zip.write_all(content).unwrap();
        }
    }
    zip.finish().unwrap();
}

#[test]
fn an_ssp_archive_unpacks_for_as_long_as_the_structure_lives() {
    let ssd = fixture("ship.ssd");
    let ssv = fixture("ship_trim.ssv");
    let dir = TempDir::create(Path::new("test")).unwrap();
    let archive = dir.path().join("ShipSteering.ssp");
    write_zip(
        &archive,
        &[
            ("SystemStructure.ssd", ssd.as_bytes()),
            ("ship_trim.ssv", ssv.as_bytes()),
            ("resources/", b""),
            ("resources/RcsController.fmu", b"fmu"),
            ("resources/SteeringGear.fmu", b"fmu"),
            ("resources/Mariner Ship.fmu", b"fmu"),
        ],
    );
    let structure = SystemStructure::from_path(&archive).unwrap();
    assert!(structure.is_unpacked_archive());
    assert_eq!(structure.validate(), Ok(()));
    assert_eq!(
        structure.ssd_file,
        PathBuf::from(format!("{}!/SystemStructure.ssd", archive.display()))
    );
    assert_eq!(
        structure.system.parameter_bindings[0].values_file,
        PathBuf::from(format!("{}!/ship_trim.ssv", archive.display()))
    );
    let gear = structure.system.component("gear").unwrap();
    let fmu = structure.component_file(gear).unwrap();
    assert_eq!(fs::read(&fmu).unwrap(), b"fmu");
    assert!(fmu.starts_with(&structure.base_dir));

    let unpacked = structure.base_dir.clone();
    let copy = structure.clone();
    drop(structure);
    assert!(unpacked.is_dir(), "a clone keeps the folder");
    drop(copy);
    assert!(!unpacked.exists(), "the folder goes with the last clone");
}

#[test]
fn errors_inside_an_archive_name_the_entry() {
    let dir = TempDir::create(Path::new("test")).unwrap();
    let archive = dir.path().join("broken.ssp");
    let ssd = edit(&fixture("ship.ssd"), r#"stopTime="300""#, r#"stopTime="x""#);
    write_zip(
        &archive,
        &[
            ("SystemStructure.ssd", ssd.as_bytes()),
            ("ship_trim.ssv", fixture("ship_trim.ssv").as_bytes()),
        ],
    );
    let error = SystemStructure::from_path(&archive).unwrap_err();
    let message = error.to_string();
    assert!(
        message.starts_with(&format!(
            "{}!/SystemStructure.ssd, line ",
            archive.display()
        )),
        "{message}"
    );

    write_zip(&archive, &[("other.ssd", ssd.as_bytes())]);
    let error = SystemStructure::from_path(&archive).unwrap_err();
    assert!(matches!(error, SspError::MissingSsd { .. }), "{error}");

    write_zip(&archive, &[("../escape.txt", b"x")]);
    let error = SystemStructure::from_path(&archive).unwrap_err();
    assert!(matches!(error, SspError::UnsafeEntry { .. }), "{error}");

    fs::write(&archive, b"not a zip").unwrap();
    let error = SystemStructure::from_path(&archive).unwrap_err();
    assert!(matches!(error, SspError::Archive { .. }), "{error}");
}

#[test]
fn a_folder_is_read_as_an_unpacked_ssp() {
    let dir = workspace(&fixture("ship.ssd"), &FMUS);
    fs::rename(
        dir.path().join("ship.ssd"),
        dir.path().join(DEFAULT_SSD_NAME),
    )
    .unwrap();
    let structure = SystemStructure::from_path(dir.path()).unwrap();
    assert_eq!(structure.validate(), Ok(()));
    let error = SystemStructure::from_path(dir.path().join("missing.ssd")).unwrap_err();
    assert!(matches!(error, SspError::Io { .. }), "{error}");
}

/// A system whose components are named by `components` and connected by
/// `(from, from_connector, to, to_connector)` (output to input).
fn system_of(components: &[&str], connections: &[(&str, &str, &str, &str)]) -> System {
    let connector = |name: &str, kind| Connector {
        name: name.to_string(),
        kind,
        value_type: Some(ConnectorType::Real),
        unit: None,
        position: Position::default(),
    };
    let mut system = System {
        name: "test".into(),
        connectors: Vec::new(),
        components: components
            .iter()
            .map(|name| Component {
                name: name.to_string(),
                source: format!("{name}.fmu"),
                kind: FMU_MIME_TYPE.into(),
                connectors: Vec::new(),
                parameter_bindings: Vec::new(),
                position: Position::default(),
            })
            .collect(),
        connections: Vec::new(),
        parameter_bindings: Vec::new(),
        position: Position::default(),
    };
    for &(from, output, to, input) in connections {
        for (owner, name, kind) in [
            (from, output, ConnectorKind::Output),
            (to, input, ConnectorKind::Input),
        ] {
            let component = system
                .components
                .iter_mut()
                .find(|c| c.name == owner)
                .unwrap();
            component.connectors.push(connector(name, kind));
        }
        system.connections.push(Connection {
            start_element: Some(from.into()),
            start_connector: output.into(),
            end_element: Some(to.into()),
            end_connector: input.into(),
            linear_transformation: None,
            position: Position::default(),
        });
    }
    system
}

#[test]
fn execution_order_follows_the_signals() {
    let chain = system_of(
        &["c", "b", "a"],
        &[("a", "y", "b", "u"), ("b", "y", "c", "u")],
    );
    let order = execution_order(&chain);
    assert_eq!(order.names(&chain), ["a", "b", "c"]);
    assert!(order.delayed_connections.is_empty());

    let independent = system_of(&["z", "y", "x"], &[]);
    assert_eq!(
        execution_order(&independent).names(&independent),
        ["z", "y", "x"]
    );

    // x waits on the b-c loop, which is entered at b, its first member.
    let looped = system_of(
        &["x", "b", "c"],
        &[
            ("b", "y", "c", "u"),
            ("c", "y", "b", "u"),
            ("c", "z", "x", "u"),
        ],
    );
    let order = execution_order(&looped);
    assert_eq!(order.names(&looped), ["b", "c", "x"]);
    assert_eq!(order.delayed_connections, [1]);
}

#[test]
fn parameter_connections_do_not_order_components() {
    let mut system = system_of(&["b", "a"], &[("a", "y", "b", "u")]);
    for component in &mut system.components {
        for connector in &mut component.connectors {
            connector.kind = match connector.kind {
                ConnectorKind::Output => ConnectorKind::CalculatedParameter,
                _ => ConnectorKind::Parameter,
            };
        }
    }
    assert!(system.flow(&system.connections[0]).is_some());
    assert_eq!(execution_order(&system).names(&system), ["b", "a"]);
}

#[test]
fn sources_resolve_as_uri_references() {
    let base = Path::new("/models");
    assert_eq!(
        resolve_uri(base, "resources/A%20B.fmu").unwrap(),
        Path::new("/models/resources/A B.fmu")
    );
    assert_eq!(
        resolve_uri(base, "file:///opt/x.fmu").unwrap(),
        Path::new("/opt/x.fmu")
    );
    assert_eq!(
        resolve_uri(base, "file:sub/x.fmu").unwrap(),
        Path::new("/models/sub/x.fmu")
    );
    assert!(
        resolve_uri(base, "https://example.com/x.fmu")
            .unwrap_err()
            .contains("https")
    );
    assert!(resolve_uri(base, "x.ssp#Variant.ssd").is_err());
    assert!(resolve_uri(base, "bad%2").is_err());
    assert!(resolve_uri(base, "").is_err());
}

#[test]
fn xs_double_follows_the_xml_schema_spelling() {
    assert_eq!(parse_xs_double("1"), Some(1.0));
    assert_eq!(parse_xs_double(" -2.5e-3 "), Some(-0.0025));
    assert_eq!(parse_xs_double("INF"), Some(f64::INFINITY));
    assert_eq!(parse_xs_double("-INF"), Some(f64::NEG_INFINITY));
    assert!(parse_xs_double("NaN").unwrap().is_nan());
    for bad in ["", "inf", "nan", "infinity", "1,5", "0x10", "1 2", "e"] {
        assert_eq!(parse_xs_double(bad), None, "{bad:?}");
    }
}

#[test]
fn positions_count_characters_from_one() {
    let text = "<a>\n  <é b='1'  c = \"2\"/>\n</a>";
    let root = parse_xml(text, Path::new("x.xml")).unwrap();
    let child = &root.children[0];
    assert_eq!(child.position, Position { line: 2, column: 3 });
    assert_eq!(
        child.attributes[0].position,
        Position { line: 2, column: 6 }
    );
    assert_eq!(
        child.attributes[1].position,
        Position {
            line: 2,
            column: 13
        }
    );
}
