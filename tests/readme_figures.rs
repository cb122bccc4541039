//! The figures the README prints for its two worked analyses, asserted at the README's own
//! rounding, read from README.md itself (so the text and the test cannot drift apart): the
//! README's command is taken from its code block and run with the built binary, and every
//! number with a ° in the paragraph that describes its result must be one this test knows how
//! to compute and must print as the README prints it. A movement word after a figure
//! ("(flexion)", "(extension)") must agree with its sign (in both models knee flexion is
//! negative knee_angle).

mod common;

use std::process::Command;

use serde_json::Value;

fn readme() -> String {
    std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/README.md")).unwrap()
}

/// The paragraph (text between blank lines) that contains `marker`.
fn paragraph<'a>(text: &'a str, marker: &str) -> &'a str {
    let at = text
        .find(marker)
        .unwrap_or_else(|| panic!("README no longer says {marker:?}"));
    let start = text[..at].rfind("\n\n").map_or(0, |i| i + 2);
    let end = text[at..].find("\n\n").map_or(text.len(), |i| at + i);
    &text[start..end]
}

/// The arguments of the README's `cargo run --release -- analyze …` command that follows
/// `after` (line continuations joined, `$T` replaced by the README's `T=…`, the `> file`
/// redirection dropped).
fn readme_command(text: &str, after: &str) -> Vec<String> {
    let from = text
        .find(after)
        .unwrap_or_else(|| panic!("README no longer has {after:?}"));
    let rest = &text[from..];
    let start = rest
        .find("cargo run --release -- analyze")
        .expect("the README's analyze command");
    let mut joined = String::new();
    for line in rest[start..].lines() {
        let (body, more) = match line.trim_end().strip_suffix('\\') {
            Some(b) => (b, true),
            None => (line, false),
        };
        joined.push_str(body);
        joined.push(' ');
        if !more {
            break;
        }
    }
    let t = rest[..start]
        .lines()
        .rev()
        .find_map(|l| l.strip_prefix("T="))
        .map(str::trim);
    let args: Vec<String> = joined
        .split_whitespace()
        .skip(4) // cargo run --release --
        .take_while(|a| !a.starts_with('>'))
        .map(|a| match t {
            Some(t) => a.replace("$T", t),
            None => a.to_string(),
        })
        .collect();
    assert_eq!(args.first().map(String::as_str), Some("analyze"));
    args
}

fn run_readme_command(args: &[String]) -> Value {
    let out = Command::new(env!("CARGO_BIN_EXE_gaitdecomp"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "the README's command failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

/// What a figure of the README is: the label that precedes it in the text and its value.
struct Figure {
    label: &'static str,
    value: f64,
}

/// Checks every `label number°` of the paragraph against `figures`, at the README's number
/// of decimals ("6e-6"-style numbers are not allowed: a bound is written "under 1e-5°"), and
/// that no ° figure of the paragraph is left unchecked.
fn check_paragraph(par: &str, figures: &[Figure]) {
    let par = &par.replace('\n', " ");
    let mut checked = Vec::new(); // byte offsets of the ° signs that were checked
    let mut problems = Vec::new();
    for f in figures {
        let key = format!("{} ", f.label);
        let Some((num_at, text)) = par.match_indices(&key).find_map(|(i, _)| {
            let after = &par[i + key.len()..];
            let n: String = after
                .chars()
                .take_while(|c| "+−-0123456789.e".contains(*c))
                .collect();
            (!n.is_empty() && after[n.len()..].starts_with('°'))
                .then(|| (i + key.len(), n.to_string()))
        }) else {
            problems.push(format!("no \"{} <number>°\" in the paragraph", f.label));
            continue;
        };
        let deg_at = num_at + text.len();
        checked.push(deg_at);
        let printed = text.replace('−', "-");
        let ok = if f.label.ends_with(" under") {
            f.value.abs() < printed.parse::<f64>().unwrap()
        } else {
            let decimals = printed.split_once('.').map_or(0, |(_, d)| d.len());
            let signed = printed.starts_with(['+', '-']);
            let ours = if signed {
                format!("{:+.*}", decimals, f.value)
            } else {
                format!("{:.*}", decimals, f.value)
            };
            ours == printed
        };
        if !ok {
            problems.push(format!(
                "README: \"{} {text}°\", computed {}",
                f.label, f.value
            ));
        }
        let after = &par[deg_at + '°'.len_utf8()..];
        for (word, negative) in [(" (flexion)", true), (" (extension)", false)] {
            if after.starts_with(word) && (f.value < 0.0) != negative {
                problems.push(format!(
                    "README: \"{} {text}°{word}\": the word disagrees with the sign",
                    f.label
                ));
            }
        }
    }
    for (i, _) in par.match_indices('°') {
        if !checked.contains(&i) {
            let from = par[..i].char_indices().rev().nth(30).map_or(0, |(j, _)| j);
            problems.push(format!(
                "a figure of the README that no test checks: \"…{}°\"",
                &par[from..i]
            ));
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

fn num(g: &Value, key: &str) -> f64 {
    g[key]
        .as_f64()
        .unwrap_or_else(|| panic!("no {key} in the result"))
}

#[test]
fn readme_fixture_figures_are_what_its_command_computes() {
    let text = readme();
    let args = readme_command(&text, "# 1. A first run");
    let doc = run_readme_command(&args);
    let g = &doc["grouped_at_t1"]["knee_angle_r"];
    let par = paragraph(&text, "The fixture is dynamically exact");
    assert_eq!(doc["method"]["t0_s"], 0.0);
    assert!(par.contains("(0–0.143 s)") && args.contains(&"0.143".to_string()));
    check_paragraph(
        par,
        &[
            Figure {
                label: "the knee flexes",
                value: -num(g, "observed_change"),
            },
            Figure {
                label: "initial knee velocity",
                value: num(g, "velocity_term_initial_speed"),
            },
            Figure {
                label: "all muscles",
                value: num(g, "all_muscles"),
            },
            Figure {
                label: "gravity + velocity",
                value: num(g, "gravity") + num(g, "velocity_coriolis_centripetal"),
            },
            Figure {
                label: "iliopsoas",
                value: num(g, "swing_iliopsoas"),
            },
            Figure {
                label: "dorsiflexors",
                value: num(g, "swing_dorsiflexors"),
            },
            Figure {
                label: "vasti",
                value: num(g, "swing_vasti"),
            },
            Figure {
                label: "rectus femoris",
                value: num(g, "swing_rectus_femoris"),
            },
            Figure {
                label: "reserves",
                value: num(g, "reserves"),
            },
            Figure {
                label: "residual under",
                value: num(g, "residual"),
            },
        ],
    );
}

#[test]
fn readme_fixture_against_the_paper_is_what_its_command_computes() {
    let text = readme();
    let args = readme_command(&text, "# 1. A first run");
    let doc = run_readme_command(&args);
    let g = &doc["grouped_at_t1"]["knee_angle_r"];
    // the table is in the paper's sign: knee flexion positive, the model's values negated
    let table = paragraph(&text, "| initial knee velocity |");
    check_paragraph(
        table,
        &[
            Figure {
                label: "initial knee velocity |",
                value: -num(g, "velocity_term_initial_speed"),
            },
            Figure {
                label: "all actuators |",
                value: -(num(g, "all_muscles") + num(g, "reserves_plus_residuals")),
            },
            Figure {
                label: "vasti (swing) |",
                value: -num(g, "swing_vasti"),
            },
            Figure {
                label: "iliopsoas (swing) |",
                value: -num(g, "swing_iliopsoas"),
            },
            Figure {
                label: "gluteus medius/minimus (stance) |",
                value: -num(g, "stance_gluteus_medius_minimus"),
            },
        ],
    );
    // the rows' "same" is what the signs say (the paper's value is the third column)
    for row in table.lines().filter(|l| l.contains("° |")) {
        let cells: Vec<&str> = row.split('|').map(str::trim).collect();
        let ours: f64 = cells[2]
            .trim_end_matches('°')
            .replace('−', "-")
            .parse()
            .unwrap();
        let paper: f64 = cells[3].replace('−', "-").parse().unwrap();
        let same = if ours.signum() == paper.signum() {
            "same"
        } else {
            "opposite"
        };
        assert_eq!(cells[4], same, "README's sign column in {row:?}");
    }
    // the next paragraphs' figures: the model-sign values and the largest reserve
    let words = paragraph(&text, "Every sign agrees");
    check_paragraph(
        words,
        &[
            Figure {
                label: "rectus femoris,",
                value: num(g, "swing_rectus_femoris"),
            },
            Figure {
                label: "dorsiflexors,",
                value: num(g, "swing_dorsiflexors"),
            },
            Figure {
                label: "and",
                value: num(g, "reserves_plus_residuals"),
            },
        ],
    );
    let trial = gaitdecomp::fixture::generate(
        gaitdecomp::fixture::DEFAULT_MODEL,
        &gaitdecomp::fixture::SwingSettings::default(),
    )
    .unwrap();
    // "at toe-off the swing iliacus and gastrocnemius are at full activation"
    for muscle in ["iliacus_r", "gastroc_r"] {
        let j = trial.actuators.iter().position(|a| a == muscle).unwrap();
        assert!(
            trial.activations[0][j] >= 1.0 - 1e-12,
            "{muscle} at toe-off: {}",
            trial.activations[0][j]
        );
    }
    let most = format!("at most {:.1} N·m", trial.largest_reserve);
    assert!(
        words.replace('\n', " ").contains(&most),
        "README should say the reserves carry {most}"
    );
}

#[test]
fn readme_gait2354_figures_are_what_its_command_computes() {
    if common::shared_dir().is_none() {
        return;
    }
    let text = readme();
    let args = readme_command(&text, "The same analysis on a real OpenSim trial");
    let doc = run_readme_command(&args);
    let g = &doc["grouped_at_t1"]["knee_angle_l"];
    let par = paragraph(&text, "It prints the paper-style knee summary");
    check_paragraph(
        par,
        &[
            Figure {
                label: "initial velocity",
                value: num(g, "velocity_term_initial_speed"),
            },
            Figure {
                label: "all muscles",
                value: num(g, "all_muscles"),
            },
            Figure {
                label: "stance-limb muscles",
                value: num(g, "stance_limb_muscles"),
            },
            Figure {
                label: "vasti",
                value: num(g, "swing_vasti"),
            },
            Figure {
                label: "iliopsoas",
                value: num(g, "swing_iliopsoas"),
            },
            Figure {
                label: "dorsiflexors",
                value: num(g, "swing_dorsiflexors"),
            },
            Figure {
                label: "residual",
                value: num(g, "residual"),
            },
        ],
    );
}
