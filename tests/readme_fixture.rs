//! The README's first command sends `fixtures/requests/standing_positions.json`: it must stay
//! the spec's `standing_positions` example, which the service tests send and check.

#[test]
fn readme_request_is_the_spec_example() {
    let spec: serde_json::Value = serde_norway::from_str(
        &std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/openapi/openapi.yaml"))
            .unwrap(),
    )
    .unwrap();
    let example = &spec["components"]["examples"]["standing_positions"]["value"];
    let fixture: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/fixtures/requests/standing_positions.json"
        ))
        .unwrap(),
    )
    .unwrap();
    assert_eq!(
        &fixture, example,
        "regenerate fixtures/requests/standing_positions.json from the spec example"
    );
}
