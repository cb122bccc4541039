//! The unit of a kinematics file's rotational columns (degrees or radians): decided from the
//! user's declaration, the file's header and the data themselves, and checked across a trial's
//! q, u and u̇ files. It belongs to the kinematics (which columns are rotational is the model's
//! knowledge), not to the storage format, which only carries the header's `inDegrees`.

use std::path::Path;

use crate::error::{Hint, Setting};
use crate::io::storage::{Storage, StorageError, TIME_TOLERANCE};

/// Unit of the rotational columns of a file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AngleUnit {
    Degrees,
    Radians,
}

impl AngleUnit {
    /// `"degrees"` or `"radians"`.
    pub fn as_str(self) -> &'static str {
        match self {
            AngleUnit::Degrees => "degrees",
            AngleUnit::Radians => "radians",
        }
    }

    fn from_in_degrees(in_degrees: bool) -> AngleUnit {
        if in_degrees {
            AngleUnit::Degrees
        } else {
            AngleUnit::Radians
        }
    }
}

/// Where the decided unit came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AngleUnitSource {
    /// The user's explicit declaration.
    User,
    /// The file's `inDegrees` header (consistent with the data).
    Header,
    /// The data's magnitudes (header absent or contradicted by proof).
    Data,
}

/// The unit decided for a file's rotational columns, why, and a warning to show the user if
/// something was overridden or guessed.
#[derive(Debug, Clone, PartialEq)]
pub struct AngleResolution {
    pub unit: AngleUnit,
    pub source: AngleUnitSource,
    pub warning: Option<String>,
}

/// Radian joint angles never exceed this in gait (2π).
pub const RADIAN_LIMIT: f64 = 2.0 * std::f64::consts::PI;
/// A rotational value above this (2π · 1.05) proves the column holds degrees.
pub const DEGREES_PROOF: f64 = 2.0 * std::f64::consts::PI * 1.05;

/// The file name of a source path, for messages that mention a second file.
/// The hint to declare the unit: `first` or `second`, named per surface.
fn explicit(first: AngleUnit, second: AngleUnit) -> Hint {
    Hint::new()
        .text("pass the unit explicitly: ")
        .setting(Setting::Angles(first))
        .text(" or ")
        .setting(Setting::Angles(second))
}

fn short_name(source: &str) -> &str {
    Path::new(source)
        .file_name()
        .and_then(|n| n.to_str())
        .unwrap_or(source)
}

/// Largest |value| over the rotational columns present: (label, signed value, time).
fn max_abs_rotational<'a>(s: &'a Storage, rotational: &[&str]) -> Option<(&'a str, f64, f64)> {
    let mut best: Option<(&str, f64, f64)> = None;
    for label in rotational {
        let Some(i) = s.column_index(label) else {
            continue;
        };
        for (r, &v) in s.column_at(i).iter().enumerate() {
            if best.is_none_or(|(_, b, _)| v.abs() > b.abs()) {
                best = Some((s.labels[i].as_str(), v, s.time[r]));
            }
        }
    }
    best
}

/// Decide the unit of the rotational columns `rotational` (labels; those absent from the file
/// are ignored) of a coordinate-valued file (q).
///
/// Let m = max |value| over the rotational columns present. Radian joint angles never exceed
/// 2π in gait, so m > 2π·1.05 ([`DEGREES_PROOF`]) proves degrees; gait in degrees always has
/// some joint moving more than 2π degrees, so m < 2π ([`RADIAN_LIMIT`]) proves radians.
/// Between the two the data prove nothing.
///
/// * `declared` (the user's explicit unit) wins unless the data contradict it: declared
///   radians with proof of degrees, or declared degrees with m < 2π → `Err` naming the column
///   and value and the option to pass instead. Otherwise `Ok(declared, User)`, with a warning
///   if the header says otherwise.
/// * No declaration, header `inDegrees=no`: proof of degrees → `Ok(Degrees, Data)` with the
///   warning that the header is wrong (the OpenSim CMC quirk: gait2392's Kinematics files);
///   otherwise `Ok(Radians, Header)`.
/// * No declaration, header `inDegrees=yes`: m < 2π → `Err` (the values look like radians);
///   otherwise `Ok(Degrees, Header)`.
/// * No declaration and no header flag: proof either way → `Ok(unit, Data)` with a warning
///   saying so; otherwise `Err` asking for an explicit unit. (OpenSim itself assumes degrees
///   for SIMM `.mot` files without a `version` line and radians for other files.)
/// * No rotational column present: nothing depends on the unit; `Ok` with the declared or
///   header unit, else `Radians` (source `Data`) and a warning.
///
/// Speeds and accelerations files take the unit of their q file, whatever their header says
/// (CMC writes u/dudt with the same, possibly wrong, header): see [`check_rate_unit`].
pub fn resolve_angle_unit(
    s: &Storage,
    rotational: &[&str],
    declared: Option<AngleUnit>,
) -> Result<AngleResolution, StorageError> {
    let header = s.in_degrees.map(AngleUnit::from_in_degrees);
    let header_text = |d: bool| if d { "inDegrees=yes" } else { "inDegrees=no" };
    let Some((label, value, t)) = max_abs_rotational(s, rotational) else {
        return Ok(match (declared, header) {
            (Some(unit), _) => AngleResolution {
                unit,
                source: AngleUnitSource::User,
                warning: None,
            },
            (None, Some(unit)) => AngleResolution {
                unit,
                source: AngleUnitSource::Header,
                warning: None,
            },
            (None, None) => AngleResolution {
                unit: AngleUnit::Radians,
                source: AngleUnitSource::Data,
                warning: Some(format!(
                    "{}: no rotational column present, the angle unit does not matter",
                    s.source
                )),
            },
        });
    };
    let m = value.abs();
    let proof_degrees = m > DEGREES_PROOF;
    let proof_radians = m < RADIAN_LIMIT;
    let reaches = format!("column '{label}' reaches {value:.3} at t = {t} s");
    let stays = format!(
        "no rotational column exceeds {m:.3} in magnitude (largest: column '{label}', \
         {value:.3} at t = {t} s)"
    );
    let contradiction = |message: String, hint: Hint| {
        StorageError::new(s.source.clone(), message)
            .in_column(label)
            .with_hint(hint)
    };

    if let Some(unit) = declared {
        if unit == AngleUnit::Radians && proof_degrees {
            return Err(contradiction(
                format!(
                    "angles were declared radians, but {reaches}: radian joint angles never \
                     exceed 2π (6.283) in gait, so these values are degrees"
                ),
                Hint::new()
                    .text("pass ")
                    .setting(Setting::Angles(AngleUnit::Degrees)),
            ));
        }
        if unit == AngleUnit::Degrees && proof_radians {
            return Err(contradiction(
                format!(
                    "angles were declared degrees, but {stays}: gait in degrees always has a \
                     joint moving more than 2π (6.283) degrees, so these values look like radians"
                ),
                Hint::new()
                    .text("pass ")
                    .setting(Setting::Angles(AngleUnit::Radians)),
            ));
        }
        let warning = match s.in_degrees {
            Some(d) if AngleUnit::from_in_degrees(d) != unit => Some(format!(
                "{}: header says {} but angles were declared {}; using {}",
                s.source,
                header_text(d),
                unit.as_str(),
                unit.as_str()
            )),
            _ => None,
        };
        return Ok(AngleResolution {
            unit,
            source: AngleUnitSource::User,
            warning,
        });
    }

    match s.in_degrees {
        Some(false) if proof_degrees => Ok(AngleResolution {
            unit: AngleUnit::Degrees,
            source: AngleUnitSource::Data,
            warning: Some(format!(
                "{}: header says inDegrees=no but column {label} reaches {value:.3}: the values \
                 are degrees (a known quirk of OpenSim CMC output); converted as degrees",
                s.source
            )),
        }),
        Some(false) => Ok(AngleResolution {
            unit: AngleUnit::Radians,
            source: AngleUnitSource::Header,
            warning: None,
        }),
        Some(true) if proof_radians => Err(contradiction(
            format!(
                "header says inDegrees=yes, but {stays}: gait in degrees always has a joint \
                 moving more than 2π (6.283) degrees, so these values look like radians"
            ),
            explicit(AngleUnit::Radians, AngleUnit::Degrees),
        )),
        Some(true) => Ok(AngleResolution {
            unit: AngleUnit::Degrees,
            source: AngleUnitSource::Header,
            warning: None,
        }),
        None if proof_degrees => Ok(AngleResolution {
            unit: AngleUnit::Degrees,
            source: AngleUnitSource::Data,
            warning: Some(format!(
                "{}: no inDegrees in the header; {reaches}, so the values are degrees",
                s.source
            )),
        }),
        None if proof_radians => Ok(AngleResolution {
            unit: AngleUnit::Radians,
            source: AngleUnitSource::Data,
            warning: Some(format!(
                "{}: no inDegrees in the header; {stays}, so the values are taken as radians",
                s.source
            )),
        }),
        None => Err(contradiction(
            format!(
                "no inDegrees in the header and the data do not tell the angle unit: the largest \
                 rotational value, {reaches}, is between 2π and 2π·1.05"
            ),
            explicit(AngleUnit::Degrees, AngleUnit::Radians),
        )),
    }
}

/// Minimum spacing of the base rows used for numerical derivatives in [`check_rate_unit`]
/// (CMC integrator steps can be microseconds apart; differencing those amplifies the 8-digit
/// rounding of the file).
const DERIVATIVE_SPACING: f64 = 2e-3;

/// How the rate columns compare with the `order`-th numerical time derivative d of the base
/// columns, pooled over the `pairs` (base column, rate column) at the base rows (spaced ≥
/// [`DERIVATIVE_SPACING`]) that the rate file also has: the correlation ρ = Σr·d / √(Σr²·Σd²)
/// and the scale k = √(Σr² / Σd²) (rate ≈ k · d). `None` if fewer than 3 rows match or either
/// side is all zero.
fn derivative_fit(
    base: &Storage,
    rate: &Storage,
    pairs: &[(usize, usize)],
    order: u8,
) -> Option<(f64, f64)> {
    let mut kept: Vec<usize> = Vec::new();
    for (i, &t) in base.time.iter().enumerate() {
        if kept
            .last()
            .is_none_or(|&k| t - base.time[k] >= DERIVATIVE_SPACING)
        {
            kept.push(i);
        }
    }
    let (mut sum_rr, mut sum_rd, mut sum_dd, mut n) = (0.0, 0.0, 0.0, 0usize);
    for w in kept.windows(3) {
        let (a, b, c) = (w[0], w[1], w[2]);
        let (ta, tb, tc) = (base.time[a], base.time[b], base.time[c]);
        let Ok(j) = rate.nearest_row(tb) else {
            continue;
        };
        if (rate.time[j] - tb).abs() > TIME_TOLERANCE {
            continue;
        }
        for &(bc, rc) in pairs {
            let q = base.column_at(bc);
            let d = if order == 1 {
                (q[c] - q[a]) / (tc - ta)
            } else {
                2.0 * ((q[c] - q[b]) / (tc - tb) - (q[b] - q[a]) / (tb - ta)) / (tc - ta)
            };
            let r = rate.column_at(rc)[j];
            sum_rr += r * r;
            sum_rd += r * d;
            sum_dd += d * d;
        }
        n += 1;
    }
    if n < 3 || sum_rr == 0.0 || sum_dd == 0.0 {
        None
    } else {
        Some((sum_rd / (sum_rr * sum_dd).sqrt(), (sum_rr / sum_dd).sqrt()))
    }
}

/// Unit of a rate file — u or u̇ — given the unit resolved for its q file `base`. The rate file
/// always takes the q file's unit: OpenSim CMC writes q, u and dudt with the same header, which
/// may be wrong (gait2392: `inDegrees=no` over degrees), and the magnitudes of speeds and
/// accelerations prove nothing (rad/s easily exceed 2π). Returns that unit (and `base_unit`'s
/// source), with a warning if the rate file's header says otherwise. Then convert q, u and u̇
/// alike with [`Storage::convert_to_radians`].
///
/// As a check that the files belong together and share the unit: at the rows of `base` that
/// `rate` also has (same time within [`TIME_TOLERANCE`]), the rotational columns of `rate` are
/// compared with the first and the second numerical time derivative of `base` (pooled over
/// columns and rows). The order whose correlation is higher is taken (so `rate` may be u or u̇
/// of a q `base`, or u̇ of a u `base`); on the real CMC files the right order correlates at
/// 0.77–1.00, the wrong one at |ρ| ≤ 0.15. If that correlation is below 0.5 nothing can be
/// concluded and a note is added to the warning. Otherwise the scale k (rate ≈ k · derivative)
/// must lie in [1/3, 3] (the CMC files: 1.00–1.56), else `Err`: k ≈ 57.3 (180/π) or ≈ 0.0175
/// (π/180) means the rate file uses the other angle unit; any other k, a wrong file or unit.
/// With fewer than 3 common rows (e.g. different sampling) or no motion the check is skipped.
pub fn check_rate_unit(
    base: &Storage,
    rate: &Storage,
    rotational: &[&str],
    base_unit: &AngleResolution,
) -> Result<AngleResolution, StorageError> {
    let unit = base_unit.unit;
    let mut warning = match rate.in_degrees {
        Some(d) if AngleUnit::from_in_degrees(d) != unit => Some(format!(
            "{}: header says inDegrees={} but the values follow {} ({}); converted as {}",
            rate.source,
            if d { "yes" } else { "no" },
            short_name(&base.source),
            unit.as_str(),
            unit.as_str()
        )),
        _ => None,
    };

    let pairs: Vec<(usize, usize)> = rotational
        .iter()
        .filter_map(|l| Some((base.column_index(l)?, rate.column_index(l)?)))
        .collect();
    let fits: Vec<(u8, (f64, f64))> = [1u8, 2]
        .into_iter()
        .filter_map(|order| Some((order, derivative_fit(base, rate, &pairs, order)?)))
        .collect();
    let best = fits
        .iter()
        .copied()
        .max_by(|a, b| a.1 .0.total_cmp(&b.1 .0));
    if let Some((order, (rho, k))) = best {
        let base_name = short_name(&base.source);
        let derivative = if order == 1 {
            "time derivative"
        } else {
            "second time derivative"
        };
        if rho < 0.5 {
            let note = format!(
                "could not verify that {} is the derivative of {base_name} (correlation {rho:.2} \
                 on the rotational columns)",
                rate.source
            );
            warning = Some(match warning {
                Some(w) => format!("{w}; {note}"),
                None => note,
            });
        } else if !(1.0 / 3.0..=3.0).contains(&k) {
            let factor = 180.0 / std::f64::consts::PI;
            let near = |f: f64| (k / f).ln().abs() < 3f64.ln();
            let message = if near(factor) {
                format!(
                    "the rotational columns are {k:.2} × the {derivative} of {base_name}'s \
                     (≈ 180/π): this file holds degrees where {base_name} holds radians"
                )
            } else if near(1.0 / factor) {
                format!(
                    "the rotational columns are {k:.4} × the {derivative} of {base_name}'s \
                     (≈ π/180): this file holds radians where {base_name} holds degrees"
                )
            } else {
                format!(
                    "the rotational columns are {k:.3} × the {derivative} of {base_name}'s \
                     instead of 1"
                )
            };
            return Err(StorageError::new(rate.source.clone(), message)
                .with_hint("check that the files come from the same run and use one angle unit"));
        }
    }
    Ok(AngleResolution {
        unit,
        source: base_unit.source,
        warning,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn q_file(in_degrees: Option<&str>, knee: &[f64]) -> Storage {
        let flag = in_degrees
            .map(|v| format!("inDegrees={v}\n"))
            .unwrap_or_default();
        let mut text = format!("q\n{flag}endheader\ntime\tknee\tpelvis_tx\n");
        for (i, k) in knee.iter().enumerate() {
            text += &format!("{}\t{k}\t50.0\n", i as f64 * 0.01);
        }
        Storage::parse(&text, "q.sto").unwrap()
    }

    const DEG: &[f64] = &[-10.0, -68.4, -30.0];
    const RAD: &[f64] = &[-0.17, -1.19, -0.5];
    const AMBIGUOUS: &[f64] = &[0.0, 6.4];
    const ROT: &[&str] = &["knee", "not_in_file"];

    #[test]
    fn angle_rule_declared() {
        use AngleUnit::*;
        let r = resolve_angle_unit(&q_file(Some("no"), DEG), ROT, Some(Degrees)).unwrap();
        assert_eq!((r.unit, r.source), (Degrees, AngleUnitSource::User));
        assert!(r.warning.unwrap().contains("inDegrees=no"));
        let r = resolve_angle_unit(&q_file(Some("yes"), DEG), ROT, Some(Degrees)).unwrap();
        assert_eq!(r.warning, None);
        let e = resolve_angle_unit(&q_file(None, DEG), ROT, Some(Radians)).unwrap_err();
        assert_eq!(e.column.as_deref(), Some("knee"));
        assert!(e.message.contains("-68.400"), "{e}");
        assert!(e.hint.unwrap().to_string().contains("--angles deg"));
        let e = resolve_angle_unit(&q_file(Some("yes"), RAD), ROT, Some(Degrees)).unwrap_err();
        assert!(e.message.contains("-1.190"), "{e}");
        assert!(e.hint.unwrap().to_string().contains("--angles rad"));
        let r = resolve_angle_unit(&q_file(None, RAD), ROT, Some(Radians)).unwrap();
        assert_eq!((r.unit, r.source), (Radians, AngleUnitSource::User));
        // Translations (pelvis_tx = 50) are not looked at.
        let r = resolve_angle_unit(&q_file(None, AMBIGUOUS), ROT, Some(Radians)).unwrap();
        assert_eq!(r.unit, Radians);
    }

    #[test]
    fn angle_rule_header_and_data() {
        use AngleUnit::*;
        use AngleUnitSource::*;
        // CMC quirk: inDegrees=no over degrees.
        let r = resolve_angle_unit(&q_file(Some("no"), DEG), ROT, None).unwrap();
        assert_eq!((r.unit, r.source), (Degrees, Data));
        let w = r.warning.unwrap();
        assert!(
            w.contains("inDegrees=no but column knee reaches -68.400"),
            "{w}"
        );
        assert!(w.contains("quirk"));
        let r = resolve_angle_unit(&q_file(Some("no"), RAD), ROT, None).unwrap();
        assert_eq!((r.unit, r.source, r.warning), (Radians, Header, None));
        let r = resolve_angle_unit(&q_file(Some("yes"), DEG), ROT, None).unwrap();
        assert_eq!((r.unit, r.source), (Degrees, Header));
        let e = resolve_angle_unit(&q_file(Some("yes"), RAD), ROT, None).unwrap_err();
        assert_eq!(e.column.as_deref(), Some("knee"));
        assert!(e.message.contains("inDegrees=yes"));
        assert!(e.hint.unwrap().to_string().contains("explicitly"));
        let r = resolve_angle_unit(&q_file(None, DEG), ROT, None).unwrap();
        assert_eq!((r.unit, r.source), (Degrees, Data));
        assert!(r.warning.is_some());
        let r = resolve_angle_unit(&q_file(None, RAD), ROT, None).unwrap();
        assert_eq!((r.unit, r.source), (Radians, Data));
        let e = resolve_angle_unit(&q_file(None, AMBIGUOUS), ROT, None).unwrap_err();
        assert!(e.hint.unwrap().to_string().contains("explicitly"));
        // The ambiguous zone follows a header flag.
        let r = resolve_angle_unit(&q_file(Some("yes"), AMBIGUOUS), ROT, None).unwrap();
        assert_eq!(r.unit, Degrees);
        // No rotational column present.
        let r = resolve_angle_unit(&q_file(None, DEG), &["hip"], None).unwrap();
        assert_eq!((r.unit, r.source), (Radians, Data));
        let r = resolve_angle_unit(&q_file(Some("yes"), DEG), &[], None).unwrap();
        assert_eq!((r.unit, r.source), (Degrees, Header));
    }

    #[test]
    fn conversion_to_radians() {
        let mut s = q_file(Some("yes"), DEG);
        s.convert_to_radians(&["knee", "absent"]);
        assert_eq!(
            s.column("knee").unwrap()[1],
            -68.4 * (std::f64::consts::PI / 180.0)
        );
        assert_eq!(s.column("pelvis_tx").unwrap(), [50.0, 50.0, 50.0]);
        assert_eq!(s.in_degrees, Some(false));
        let r = resolve_angle_unit(&s, &["knee"], None).unwrap();
        assert_eq!(r.unit, AngleUnit::Radians);
    }

    fn series(name: &str, flag: &str, f: impl Fn(f64) -> f64) -> Storage {
        let time: Vec<f64> = (0..20).map(|i| i as f64 * 0.01).collect();
        let mut s = Storage::from_columns(
            name,
            vec!["knee".into()],
            time.clone(),
            vec![time.iter().map(|&t| f(t)).collect()],
        )
        .unwrap();
        s.in_degrees = Some(flag == "yes");
        s
    }

    #[test]
    fn rate_unit_follows_q() {
        let q = series("q", "no", |t| 60.0 * (3.0 * t).sin());
        let u = series("u", "no", |t| 180.0 * (3.0 * t).cos());
        let qr = resolve_angle_unit(&q, &["knee"], None).unwrap();
        assert_eq!(qr.unit, AngleUnit::Degrees);
        let ur = check_rate_unit(&q, &u, &["knee"], &qr).unwrap();
        assert_eq!(ur.unit, AngleUnit::Degrees);
        assert!(ur.warning.unwrap().contains("inDegrees=no"));
        // u in rad/s while q in degrees.
        let u_rad = series("u", "yes", |t| (180.0 * (3.0 * t).cos()).to_radians());
        let e = check_rate_unit(&q, &u_rad, &["knee"], &qr).unwrap_err();
        assert!(e.message.contains("π/180"), "{e}");
        let u_bad = series("u", "no", |t| 5.0 * 180.0 * (3.0 * t).cos());
        let e = check_rate_unit(&q, &u_bad, &["knee"], &qr).unwrap_err();
        assert!(
            e.message.contains("5.0") && e.message.contains("instead of 1"),
            "{e}"
        );
        // udot against q (second derivative) or against u (first derivative).
        let a = series("a", "yes", |t| -540.0 * (3.0 * t).sin());
        let ar = check_rate_unit(&q, &a, &["knee"], &qr).unwrap();
        assert_eq!((ar.unit, ar.warning), (AngleUnit::Degrees, None));
        assert!(check_rate_unit(&u, &a, &["knee"], &qr).is_ok());
        let a_rad = series("a", "no", |t| (-540.0 * (3.0 * t).sin()).to_radians());
        let e = check_rate_unit(&q, &a_rad, &["knee"], &qr).unwrap_err();
        assert!(e.message.contains("second time derivative"), "{e}");
        assert!(e.message.contains("π/180"), "{e}");
        let a_deg = series("a", "yes", |t| (-540.0 * (3.0 * t).sin()).to_degrees());
        let rad = AngleResolution {
            unit: AngleUnit::Radians,
            source: AngleUnitSource::User,
            warning: None,
        };
        let e = check_rate_unit(&q, &a_deg, &["knee"], &rad).unwrap_err();
        assert!(e.message.contains("180/π"), "{e}");
        // Unrelated values: cannot verify, a note in the warning.
        let noise = series("n", "yes", |t| {
            if (t * 100.0).round() as i64 % 2 == 0 {
                1.0
            } else {
                -1.0
            }
        });
        let w = check_rate_unit(&q, &noise, &["knee"], &qr)
            .unwrap()
            .warning
            .unwrap();
        assert!(w.contains("could not verify"), "{w}");
        // No common time stamps: check skipped.
        let mut shifted = u_rad.clone();
        shifted.time.iter_mut().for_each(|t| *t += 0.005);
        assert!(check_rate_unit(&q, &shifted, &["knee"], &qr).is_ok());
    }
}
