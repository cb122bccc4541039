//! Contributor groups of the 2004 paper: all muscles, all actuators, gravity + velocity,
//! reserves/residuals, anatomical groups per limb (swing vs stance), trunk, uni- vs biarticular,
//! and caller-defined groups.
//!
//! The anatomical mapping works by muscle name on OpenSim's gait models — the legacy ones
//! (gait2392, gait2354, gait10dof18musc and the models derived from them) and the current ones
//! (Rajagopal2015/2016, LaiUhlrich2022, which share the Rajagopal model's 80 muscle names): the
//! side suffix (`_r`, `_l`) is removed and the base name is looked up in [`ANATOMICAL_GROUPS`].
//! The two naming schemes do not overlap (`vas_int` vs `vasint`, `sar` vs `sart`, …), so the
//! Rajagopal names change nothing for the legacy models. A caller can replace the member list of
//! any group or add groups of its own.

use std::collections::BTreeMap;

/// Anatomical groups and the base muscle names (side suffix removed) that belong to each, as
/// named in OpenSim's gait models: in each list the legacy names (gait2392, gait2354,
/// gait10dof18musc) come first, then the Rajagopal2015/2016 and LaiUhlrich2022 names (the member
/// lists of the OpenSim-based `rajagopal2016_walk/induced_positions.json`); the names both share
/// (semimem, semiten, iliacus, psoas, soleus, grac, tfl) are listed once.
pub const ANATOMICAL_GROUPS: &[(&str, &[&str])] = &[
    (
        "vasti",
        &[
            "vas_int", "vas_med", "vas_lat", "vasti", "vasint", "vaslat", "vasmed",
        ],
    ),
    ("rectus_femoris", &["rect_fem", "recfem"]),
    (
        "hamstrings_biarticular",
        &["bifemlh", "semimem", "semiten", "hamstrings", "bflh"],
    ),
    ("biceps_femoris_short_head", &["bifemsh", "bfsh"]),
    ("iliopsoas", &["iliacus", "psoas", "iliopsoas"]),
    (
        "gastrocnemius",
        &["med_gas", "lat_gas", "gastroc", "gas", "gaslat", "gasmed"],
    ),
    ("soleus", &["soleus"]),
    (
        "dorsiflexors",
        &[
            "tib_ant", "ext_dig", "ext_hal", "per_tert", "edl", "ehl", "tibant",
        ],
    ),
    (
        "gluteus_medius_minimus",
        &[
            "glut_med1",
            "glut_med2",
            "glut_med3",
            "glut_min1",
            "glut_min2",
            "glut_min3",
            "glut_med",
            "glut_min",
            "glmed1",
            "glmed2",
            "glmed3",
            "glmin1",
            "glmin2",
            "glmin3",
        ],
    ),
    (
        "gluteus_maximus",
        &[
            "glut_max1",
            "glut_max2",
            "glut_max3",
            "glut_max",
            "glmax1",
            "glmax2",
            "glmax3",
        ],
    ),
    (
        "adductors",
        &[
            "add_mag1",
            "add_mag2",
            "add_mag3",
            "add_long",
            "add_brev",
            "add_mag",
            "pect",
            "grac",
            "addbrev",
            "addlong",
            "addmagDist",
            "addmagIsch",
            "addmagMid",
            "addmagProx",
        ],
    ),
    ("sartorius", &["sar", "sart"]),
    ("tensor_fasciae_latae", &["tfl"]),
    (
        "plantarflexors_other",
        &[
            "tib_post", "flex_dig", "flex_hal", "per_brev", "per_long", "fdl", "fhl", "perbrev",
            "perlong", "tibpost",
        ],
    ),
    (
        "hip_external_rotators",
        &["quad_fem", "gem", "peri", "piri"],
    ),
];

/// Trunk muscles (gait2392, gait2354): in neither limb group. Rajagopal2016 and LaiUhlrich2022
/// have none (their lumbar coordinates are driven by coordinate actuators).
pub const TRUNK_MUSCLES: &[&str] = &["ercspn", "intobl", "extobl"];

/// A side of the body.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Side {
    Right,
    Left,
}

impl Side {
    pub fn suffix(self) -> &'static str {
        match self {
            Side::Right => "_r",
            Side::Left => "_l",
        }
    }

    pub fn other(self) -> Side {
        match self {
            Side::Right => Side::Left,
            Side::Left => Side::Right,
        }
    }

    pub fn letter(self) -> &'static str {
        match self {
            Side::Right => "r",
            Side::Left => "l",
        }
    }

    /// The side of a name (by its `_r`/`_l` suffix).
    pub fn of(name: &str) -> Option<Side> {
        if name.ends_with("_r") {
            Some(Side::Right)
        } else if name.ends_with("_l") {
            Some(Side::Left)
        } else {
            None
        }
    }
}

/// The name without its side suffix.
pub fn base_name(name: &str) -> &str {
    name.strip_suffix("_r")
        .or_else(|| name.strip_suffix("_l"))
        .unwrap_or(name)
}

/// Caller overrides: replaced member lists of anatomical groups (by base name) and extra
/// groups (by contributor name).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct GroupOverrides {
    pub anatomical: BTreeMap<String, Vec<String>>,
    pub custom: BTreeMap<String, Vec<String>>,
}

/// What we know of one muscle for grouping.
#[derive(Debug, Clone)]
pub struct MuscleInfo {
    pub name: String,
    /// Joints crossed (hip, knee, ankle_foot, back), sorted.
    pub joints: Vec<String>,
}

/// The anatomical group of a muscle's base name, if any.
pub fn anatomical_group(base: &str, overrides: &GroupOverrides) -> Option<String> {
    for (g, members) in &overrides.anatomical {
        if members.iter().any(|m| m == base) {
            return Some(g.clone());
        }
    }
    ANATOMICAL_GROUPS
        .iter()
        .filter(|(g, _)| !overrides.anatomical.contains_key(*g))
        .find(|(_, members)| members.contains(&base))
        .map(|(g, _)| g.to_string())
}

/// Builds the paper-style groups (group name → member contributor names), in reporting order.
/// `muscles`: the muscle contributors; `reserves`, `residuals`: CMC actuators by kind (their
/// three groups are always listed, empty when the run has none, as the references do);
/// `model_actuators`: the model's own non-muscle actuators (e.g. the Rajagopal arm and lumbar
/// CoordinateActuators), in a group of their own when there are any.
pub fn muscle_groups(
    muscles: &[MuscleInfo],
    reserves: &[String],
    residuals: &[String],
    model_actuators: &[String],
    swing: Side,
    overrides: &GroupOverrides,
) -> Vec<(String, Vec<String>)> {
    let mut out: Vec<(String, Vec<String>)> = Vec::new();
    let mut push = |name: &str, members: Vec<String>| {
        if !members.is_empty() {
            out.push((name.to_string(), members));
        }
    };
    push(
        "all_muscles",
        muscles.iter().map(|m| m.name.clone()).collect(),
    );
    push("gravity", vec!["gravity".into()]);
    push("velocity_coriolis_centripetal", vec!["velocity".into()]);
    out.push(("reserves".into(), reserves.to_vec()));
    out.push(("residuals".into(), residuals.to_vec()));
    let mut rr = residuals.to_vec();
    rr.extend(reserves.iter().cloned());
    out.push(("reserves_plus_residuals".into(), rr));
    let mut push = |name: &str, members: Vec<String>| {
        if !members.is_empty() {
            out.push((name.to_string(), members));
        }
    };
    push("model_actuators", model_actuators.to_vec());
    let stance = swing.other();
    let mut group_names: Vec<String> = ANATOMICAL_GROUPS
        .iter()
        .map(|(g, _)| g.to_string())
        .collect();
    for g in overrides.anatomical.keys() {
        if !group_names.contains(g) {
            group_names.push(g.clone());
        }
    }
    let in_group = |m: &MuscleInfo, g: &str, side: Side| {
        Side::of(&m.name) == Some(side)
            && anatomical_group(base_name(&m.name), overrides).as_deref() == Some(g)
    };
    for g in &group_names {
        for (label, side) in [("swing", swing), ("stance", stance)] {
            push(
                &format!("{label}_{g}"),
                muscles
                    .iter()
                    .filter(|m| in_group(m, g, side))
                    .map(|m| m.name.clone())
                    .collect(),
            );
        }
    }
    let is_trunk = |m: &MuscleInfo| TRUNK_MUSCLES.contains(&base_name(&m.name));
    // the swing biarticular hamstrings, then the short head (each in model order), as the
    // OpenSim-based references list them (bflh, semimem, semiten, bfsh in Rajagopal)
    push(
        "hamstrings_incl_bifemsh_swing",
        ["hamstrings_biarticular", "biceps_femoris_short_head"]
            .iter()
            .flat_map(|g| muscles.iter().filter(move |m| in_group(m, g, swing)))
            .map(|m| m.name.clone())
            .collect(),
    );
    let limb = |side: Side| {
        muscles
            .iter()
            .filter(|m| Side::of(&m.name) == Some(side) && !is_trunk(m))
            .collect::<Vec<_>>()
    };
    push(
        "swing_limb_muscles",
        limb(swing).iter().map(|m| m.name.clone()).collect(),
    );
    push(
        "stance_limb_muscles",
        limb(stance).iter().map(|m| m.name.clone()).collect(),
    );
    push(
        "trunk_muscles",
        muscles
            .iter()
            .filter(|m| is_trunk(m))
            .map(|m| m.name.clone())
            .collect(),
    );
    for (label, side) in [("swing", swing), ("stance", stance)] {
        let l = limb(side);
        push(
            &format!("{label}_uniarticular"),
            l.iter()
                .filter(|m| m.joints.len() == 1)
                .map(|m| m.name.clone())
                .collect(),
        );
        push(
            &format!("{label}_biarticular"),
            l.iter()
                .filter(|m| m.joints.len() >= 2)
                .map(|m| m.name.clone())
                .collect(),
        );
    }
    for (g, members) in &overrides.custom {
        push(g, members.clone());
    }
    out
}

/// The joint class of a joint name: hip, knee, ankle_foot, back (None for the root/others).
pub fn joint_class(joint: &str) -> Option<&'static str> {
    let j = joint.to_ascii_lowercase();
    if j.contains("hip") {
        Some("hip")
    } else if j.contains("knee") {
        Some("knee")
    } else if j.contains("ankle")
        || j.contains("subtalar")
        || j.contains("mtp")
        || j.contains("toe")
    {
        Some("ankle_foot")
    } else if j.contains("back") || j.contains("lumbar") || j.contains("spine") {
        Some("back")
    } else {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_base_name_is_in_one_group() {
        let mut seen = BTreeMap::new();
        for (g, members) in ANATOMICAL_GROUPS {
            for m in *members {
                if let Some(other) = seen.insert(*m, *g) {
                    panic!("{m} is in {other} and {g}");
                }
            }
        }
        for t in TRUNK_MUSCLES {
            assert!(!seen.contains_key(t), "trunk muscle {t} in a limb group");
        }
    }

    #[test]
    fn rajagopal_and_legacy_names_of_the_same_group() {
        let none = GroupOverrides::default();
        for (legacy, rajagopal, group) in [
            ("vas_lat", "vaslat", "vasti"),
            ("rect_fem", "recfem", "rectus_femoris"),
            ("bifemlh", "bflh", "hamstrings_biarticular"),
            ("bifemsh", "bfsh", "biceps_femoris_short_head"),
            ("med_gas", "gasmed", "gastrocnemius"),
            ("tib_ant", "tibant", "dorsiflexors"),
            ("glut_med1", "glmed1", "gluteus_medius_minimus"),
            ("glut_max3", "glmax3", "gluteus_maximus"),
            ("add_long", "addmagIsch", "adductors"),
            ("sar", "sart", "sartorius"),
            ("tib_post", "perlong", "plantarflexors_other"),
            ("peri", "piri", "hip_external_rotators"),
        ] {
            assert_eq!(anatomical_group(legacy, &none).as_deref(), Some(group));
            assert_eq!(anatomical_group(rajagopal, &none).as_deref(), Some(group));
        }
    }
}
