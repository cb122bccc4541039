//! Gait events from the data: toe-off and heel strike of a foot from its vertical ground
//! reaction (threshold crossings with hysteresis), peak knee flexion in swing from kinematics
//! (in the model's own sign of knee flexion: see [`crate::analysis::conventions`]).

use crate::analysis::conventions::FlexionSign;
use crate::error::{Field, Hint, InputError};

/// A foot's contact transitions found in a vertical-force series.
#[derive(Debug, Clone, PartialEq)]
pub struct ContactEvents {
    /// Times (s) of the first sample at or below the threshold after stance.
    pub toe_off: Vec<f64>,
    /// Times (s) of the first sample above threshold + hysteresis after swing.
    pub heel_strike: Vec<f64>,
}

/// Finds toe-offs and heel strikes: the foot is in stance while F_y > `threshold`; it leaves
/// stance at the first sample with F_y ≤ `threshold` and re-enters it only when F_y exceeds
/// `threshold + hysteresis` (N), so noise around the threshold does not create events.
pub fn contact_events(time: &[f64], fy: &[f64], threshold: f64, hysteresis: f64) -> ContactEvents {
    let mut ev = ContactEvents {
        toe_off: vec![],
        heel_strike: vec![],
    };
    if time.is_empty() {
        return ev;
    }
    let mut stance = fy[0] > threshold;
    for (&t, &f) in time.iter().zip(fy).skip(1) {
        if stance && f <= threshold {
            stance = false;
            ev.toe_off.push(t);
        } else if !stance && f > threshold + hysteresis {
            stance = true;
            ev.heel_strike.push(t);
        }
    }
    ev
}

/// The swing analysed: from a toe-off to peak knee flexion (or to the next heel strike).
#[derive(Debug, Clone, PartialEq)]
pub struct Swing {
    pub toe_off_s: f64,
    pub next_heel_strike_s: Option<f64>,
    /// Kinematics rows of the interval start and end.
    pub start_row: usize,
    pub end_row: usize,
    /// The toe-off lies before the kinematics: the interval starts at their first row.
    pub clamped_to_first_frame: bool,
    pub notes: Vec<String>,
}

/// What ends the interval.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EndEvent {
    PeakKneeFlexion,
    HeelStrike,
}

/// Chooses the first swing (toe-off → next heel strike) that overlaps the kinematics and the
/// interval within it: t0 = the first kinematics row at or after toe-off (the first row when
/// toe-off precedes the kinematics); t1 = the row of peak knee flexion before the next heel
/// strike, or the last row before heel strike. `knee`: the knee angle at the kinematics rows and
/// the model's sign of knee flexion — peak flexion is the **maximum** of the knee angle when
/// flexion is positive (Rajagopal, LaiUhlrich), the **minimum** when it is negative (gait2354,
/// gait2392, gait10dof); the first such row when several are equal. When that sign was assumed
/// (the coordinate's range did not tell), the swing's notes say so.
pub fn find_swing(
    events: &ContactEvents,
    kin_time: &[f64],
    knee: Option<(&[f64], &FlexionSign)>,
    end: EndEvent,
    side: &str,
) -> Result<Swing, InputError> {
    let (k0, k1) = (kin_time[0], kin_time[kin_time.len() - 1]);
    if events.toe_off.is_empty() {
        return Err(InputError::new("event-not-found", format!("no toe-off of the {side} foot in the ground reaction data: its vertical force never falls to the threshold after stance"))
            .with_hint(Hint::new().text("check which ExternalForce is applied to that foot, or give the interval with ").field(Field::Interval)));
    }
    let mut notes = Vec::new();
    for &to in &events.toe_off {
        let hs = events.heel_strike.iter().copied().find(|&h| h > to);
        let swing_end = hs.unwrap_or(f64::INFINITY);
        if swing_end < k0 || to > k1 {
            continue;
        }
        let clamped = to < k0;
        let start_row = kin_time.partition_point(|&t| t < to - 1e-12);
        if start_row >= kin_time.len() {
            continue;
        }
        if clamped {
            notes.push(format!(
                "toe-off at {} s precedes the kinematics ({} s): the interval starts at their \
                 first row, {} s, not at the toe-off",
                secs(to),
                secs(k0),
                secs(kin_time[start_row])
            ));
        }
        let last_row = kin_time
            .partition_point(|&t| t < swing_end)
            .saturating_sub(1);
        if last_row <= start_row {
            continue;
        }
        if hs.is_none() || swing_end > k1 {
            notes.push(format!(
                "the heel strike after this toe-off is not inside the kinematics (they end at {} \
                 s)",
                secs(k1)
            ));
        }
        let end_row = match end {
            EndEvent::HeelStrike => last_row,
            EndEvent::PeakKneeFlexion => {
                let (q, flexion) = knee.ok_or_else(|| {
                    InputError::new("unknown-coordinate", format!("peak knee flexion needs the coordinate knee_angle_{side}, which the model lacks")).with_hint(Hint::new().text("end the interval at heel-strike or give ").field(Field::Interval))
                })?;
                let best = peak_flexion_row(q, start_row, last_row, flexion);
                if best == start_row {
                    return Err(InputError::new("event-not-found", format!("peak knee flexion of the {side} swing not found: knee flexion does not increase after toe-off at {to} s ({})", flexion.convention())));
                }
                notes.extend(flexion.note());
                best
            }
        };
        return Ok(Swing {
            toe_off_s: to,
            next_heel_strike_s: hs,
            start_row,
            end_row,
            clamped_to_first_frame: clamped,
            notes,
        });
    }
    Err(InputError::new(
        "event-not-found",
        format!("no swing of the {side} foot overlaps the kinematics [{k0}, {k1}] s (toe-offs at {:?} s, heel strikes at {:?} s)", events.toe_off, events.heel_strike),
    )
    .with_hint(Hint::new().text("analyse the other side or give the interval with ").field(Field::Interval)))
}

/// The first row of `first..=last` where `q` is furthest in flexion (by `flexion`'s sign).
pub fn peak_flexion_row(q: &[f64], first: usize, last: usize, flexion: &FlexionSign) -> usize {
    let mut best = first;
    for r in first..=last {
        if flexion.more_flexed(q[r], q[best]) {
            best = r;
        }
    }
    best
}

/// A time in seconds for a message: rounded to the microsecond (0.83, not 0.8300000000000001).
pub fn secs(t: f64) -> String {
    format!("{}", (t * 1e6).round() / 1e6)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hysteresis_suppresses_chatter() {
        let t: Vec<f64> = (0..10).map(|i| i as f64 * 0.1).collect();
        let f = [500.0, 300.0, 9.0, 11.0, 9.0, 0.0, 0.0, 30.0, 400.0, 600.0];
        let e = contact_events(&t, &f, 10.0, 0.0);
        assert_eq!(e.toe_off.len(), 2);
        let e = contact_events(&t, &f, 10.0, 5.0);
        assert_eq!(e.toe_off, vec![0.2]);
        assert_eq!(e.heel_strike, vec![0.7000000000000001]);
    }
}
