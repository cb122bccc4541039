//! `Function` against OpenSim 4.6 itself: tests/data/function_oracle.json is written by
//! tools/oracle/functions.py (see its header to regenerate), which has OpenSim read each XML
//! snippet and records calcValue / calcDerivative({0}) / calcDerivative({0,0}) at many x,
//! including knots, points within OpenSim's end tolerance and extrapolation.
//!
//! The implementation mirrors OpenSim's arithmetic operation by operation, and every number
//! agrees to the last bit (as the README says: "bit-identical", 52 cases): the test asserts
//! exactly that (the same bits, NaN or not) and the number of cases. The relative deviation is
//! still printed per class (measured against max(|OpenSim value|, 1e-3 x the case's largest
//! magnitude in that column)), to tell a last-bit difference on another platform's libm from a
//! real one if this ever fails there.

use std::collections::BTreeMap;

use gaitdecomp::model::Function;
use serde_json::Value;

/// The number of cases the README states (`tools/oracle/functions.py` writes them).
const CASES: usize = 52;

#[test]
fn functions_agree_with_opensim() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/function_oracle.json"
    );
    let text = std::fs::read_to_string(path).expect("read function_oracle.json");
    let doc: Value = serde_json::from_str(&text).expect("parse function_oracle.json");
    let cases = doc["cases"].as_array().expect("cases");
    assert_eq!(
        cases.len(),
        CASES,
        "the README says {CASES} cases: regenerated oracle? update the README's validation table"
    );

    // per OpenSim class: (max relative deviation, points, bit-exact numbers, numbers)
    let mut stats: BTreeMap<String, (f64, usize, usize, usize)> = BTreeMap::new();
    let mut failures = Vec::new();
    for case in cases {
        let name = case["name"].as_str().unwrap();
        let class = case["class"].as_str().unwrap();
        let xml = case["xml"].as_str().unwrap();
        let doc =
            roxmltree::Document::parse(xml).unwrap_or_else(|e| panic!("{name}: bad XML: {e}"));
        let f = Function::from_xml(doc.root_element()).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(f.type_name(), class, "{name}: type name");

        let points: Vec<[f64; 4]> = case["points"]
            .as_array()
            .unwrap()
            .iter()
            .map(|p| {
                let p = p.as_array().unwrap();
                [0, 1, 2, 3].map(|i| p[i].as_f64().unwrap())
            })
            .collect();
        let mut scale = [0.0f64; 3];
        for p in &points {
            for c in 0..3 {
                scale[c] = scale[c].max(p[c + 1].abs());
            }
        }
        let st = stats.entry(class.to_string()).or_insert((0.0, 0, 0, 0));
        for p in &points {
            let x = p[0];
            let got = f.derivs(x);
            assert_eq!(
                got[0].to_bits(),
                f.value(x).to_bits(),
                "{name}: value() != derivs()[0] at {x}"
            );
            st.1 += 1;
            for c in 0..3 {
                let want = p[c + 1];
                let err = (got[c] - want).abs();
                let denom = want.abs().max(scale[c] * 1e-3).max(f64::MIN_POSITIVE);
                let rel = if err == 0.0 { 0.0 } else { err / denom };
                st.0 = st.0.max(rel);
                st.3 += 1;
                if got[c].to_bits() == want.to_bits() {
                    st.2 += 1;
                } else {
                    failures.push(format!(
                        "{name} ({class}) at x = {x:e}: column {c}: got {:e}, OpenSim {want:e} (rel {rel:e})",
                        got[c]
                    ));
                }
            }
        }
    }
    for (class, (max_rel, npts, exact, total)) in &stats {
        eprintln!(
            "{class:28} {npts:5} points  max rel dev {max_rel:9.2e}  bit-exact {exact}/{total}"
        );
    }
    assert!(
        failures.is_empty(),
        "{} numbers not bit-identical to OpenSim:\n{}",
        failures.len(),
        failures.join("\n")
    );
}
