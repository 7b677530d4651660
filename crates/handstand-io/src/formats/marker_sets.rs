//! The marker sets and keypoint layouts that labs and pose tools write, by name
//! (docs/INPUT.md, "Marker sets and joint centres"): which markers are landmarks the model's
//! joints can be found from.
//!
//! Names compare as `markers::normalize` makes them: the subject prefix (`Matt:`) dropped,
//! letters and digits only, lower case, so `R.ASIS`, `RASI`, `r_asis` differ only where the
//! sets differ. A sided name is a side word (`r`, `right`, `re`, `rechts`; `l`, `left`, `li`,
//! `links`) before or after the landmark's word: `RWRA`, `right_wrist`, `Schulter re`.

/// What a marker marks, as far as the model's four joints care.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Landmark {
    /// A joint centre estimate (a pose tool's keypoint, a capture program's virtual marker).
    WristJoint,
    ShoulderJoint,
    HipJoint,
    AnkleJoint,
    /// The two wrist markers across the wrist (Plug-in Gait's wrist bar, the styloids).
    WristA,
    WristB,
    /// One marker at the wrist.
    WristMarker,
    /// The acromion (Plug-in Gait's SHO).
    Acromion,
    /// A joint centre estimate of the elbow (a pose tool's keypoint).
    ElbowJoint,
    /// The lateral and medial humeral epicondyles (Plug-in Gait's ELB is the lateral one).
    LateralEpicondyle,
    MedialEpicondyle,
    /// Pelvis: anterior and posterior superior iliac spines; the sacral marker, unsided.
    Asis,
    Psis,
    Sacrum,
    /// The greater trochanter.
    Trochanter,
    LateralMalleolus,
    MedialMalleolus,
    /// Any other marker of the set: it only helps to recognise the set.
    Other,
}

/// A marker set: its name, where its names come from, and its landmarks' words.
#[derive(Debug)]
pub struct MarkerSetDef {
    pub name: &'static str,
    pub source: &'static str,
    /// Landmarks with a side, each with its words (normalized, without the side).
    pub sided: &'static [(Landmark, &'static [&'static str])],
    /// Landmarks without a side (normalized names).
    pub unsided: &'static [(Landmark, &'static [&'static str])],
}

use Landmark::*;

/// The built-in marker sets. A tie goes to the earlier: a set that is part of another comes
/// first (Plug-in Gait's upper body and the Helen Hayes lower body before its full body), so a
/// file is named by the smallest set that holds all it matched.
pub const MARKER_SETS: &[MarkerSetDef] = &[
    MarkerSetDef {
        name: "Plug-in Gait upper body",
        source: "Vicon, Plug-in Gait Reference Guide: marker placement (upper body)",
        sided: &[
            (WristA, &["wra"]),
            (WristB, &["wrb"]),
            (Acromion, &["sho"]),
            (LateralEpicondyle, &["elb"]),
            (Other, &["fhd", "bhd", "ups", "frm", "fin"]),
        ],
        unsided: &[(Other, &["c7", "t10", "clav", "strn", "rbak"])],
    },
    MarkerSetDef {
        name: "Helen Hayes / Davis lower body",
        source: "Davis, Õunpuu, Tyburski and Gage (1991), Hum. Mov. Sci. 10:575-587; Kadaba, Ramakrishnan and Wootten (1990), J. Orthop. Res. 8:383-392",
        sided: &[
            (Asis, &["asi", "asis"]),
            (LateralMalleolus, &["ank"]),
            (Other, &["thi", "kne", "tib", "hee", "toe"]),
        ],
        unsided: &[(Sacrum, &["sacr", "sacrum"])],
    },
    MarkerSetDef {
        name: "Plug-in Gait full body",
        source: "Vicon, Plug-in Gait Reference Guide: marker placement (full body)",
        sided: &[
            (WristA, &["wra"]),
            (WristB, &["wrb"]),
            (Acromion, &["sho"]),
            (Asis, &["asi"]),
            (Psis, &["psi"]),
            (LateralMalleolus, &["ank"]),
            (HipJoint, &["hjc"]),
            (LateralEpicondyle, &["elb"]),
            (
                Other,
                &["fhd", "bhd", "ups", "frm", "fin", "thi", "kne", "tib", "hee", "toe"],
            ),
        ],
        unsided: &[
            (Sacrum, &["sacr"]),
            (Other, &["c7", "t10", "clav", "strn", "rbak"]),
        ],
    },
    MarkerSetDef {
        name: "OpenCap / Pose2Sim (_study markers)",
        source: "OpenCap (Uhlrich et al. 2023, PLoS Comput. Biol. 19:e1011462) and Pose2Sim marker augmentation: the LaiUhlrich2022 _study markers",
        sided: &[
            (Acromion, &["shoulderstudy"]),
            (WristA, &["lwriststudy"]),
            (WristB, &["mwriststudy"]),
            (Asis, &["asisstudy"]),
            (Psis, &["psisstudy"]),
            (HipJoint, &["hjcstudy"]),
            (LateralMalleolus, &["anklestudy"]),
            (MedialMalleolus, &["manklestudy"]),
            (LateralEpicondyle, &["lelbowstudy"]),
            (MedialEpicondyle, &["melbowstudy"]),
            (
                Other,
                &[
                    "kneestudy", "mkneestudy", "toestudy",
                    "5metastudy", "calcstudy", "thigh1study", "sh1study",
                ],
            ),
        ],
        unsided: &[(Other, &["c7study"])],
    },
    MarkerSetDef {
        name: "OpenPose BODY_25 / COCO / HALPE_26 keypoints",
        source: "OpenPose output format (BODY_25, COCO); AlphaPose HALPE_26, as Pose2Sim names them",
        sided: &[
            (WristJoint, &["wrist"]),
            (ShoulderJoint, &["shoulder"]),
            (HipJoint, &["hip"]),
            (AnkleJoint, &["ankle"]),
            (ElbowJoint, &["elbow"]),
            (Other, &["knee", "eye", "ear", "bigtoe", "smalltoe", "heel"]),
        ],
        unsided: &[(Other, &["nose", "neck", "midhip", "head"])],
    },
    MarkerSetDef {
        name: "MediaPipe BlazePose keypoints",
        source: "MediaPipe Pose landmark model: the 33 landmark names",
        sided: &[
            (WristJoint, &["wrist"]),
            (ShoulderJoint, &["shoulder"]),
            (HipJoint, &["hip"]),
            (AnkleJoint, &["ankle"]),
            (ElbowJoint, &["elbow"]),
            (
                Other,
                &[
                    "knee", "heel", "footindex", "pinky", "index", "thumb", "eyeinner",
                    "eyeouter", "eye", "ear", "mouth",
                ],
            ),
        ],
        unsided: &[(Other, &["nose"])],
    },
    MarkerSetDef {
        name: "Codamotion",
        source: "Codamotion gait and upper-limb marker sets (ODIN labels R./L. + landmark)",
        sided: &[
            (Acromion, &["shoulder"]),
            (WristMarker, &["wrist"]),
            (Asis, &["asis"]),
            (Psis, &["psis"]),
            (LateralMalleolus, &["ankle"]),
            (LateralEpicondyle, &["elbow"]),
            (Other, &["thigh", "knee", "shank", "heel", "toe", "meta"]),
        ],
        unsided: &[],
    },
    MarkerSetDef {
        name: "Qualisys sports (anatomical landmarks)",
        source: "Qualisys sports marker set; landmark abbreviations after Cappozzo et al. (1995), Clin. Biomech. 10:171-178",
        sided: &[
            (Acromion, &["sae"]),
            (WristA, &["rsp"]),
            (WristB, &["usp"]),
            (Asis, &["ias"]),
            (Psis, &["ips"]),
            (Trochanter, &["ftc"]),
            (LateralMalleolus, &["fal"]),
            (MedialMalleolus, &["tam"]),
            (LateralEpicondyle, &["hle"]),
            (MedialEpicondyle, &["hme"]),
            (Other, &["fle", "fme", "fcc", "fm1", "fm2", "fm5", "hm2", "hm5"]),
        ],
        unsided: &[(Other, &["sjn", "sxs", "cv7", "tv10"])],
    },
    MarkerSetDef {
        name: "Motion Analysis (Helen Hayes)",
        source: "Motion Analysis Corporation, Cortex/EVaRT Helen Hayes marker set",
        sided: &[
            (WristMarker, &["wri", "wrist"]),
            (Acromion, &["sho", "shoulder"]),
            (Asis, &["asi", "asis"]),
            (LateralMalleolus, &["ank", "ankle"]),
            (LateralEpicondyle, &["elb", "elbow"]),
            (Other, &["thi", "thigh", "kne", "knee", "tib", "shank", "hee", "heel", "toe"]),
        ],
        unsided: &[(Sacrum, &["vsac", "vsacral", "sacral"]), (Other, &["offset", "fronthead", "tophead"])],
    },
    MarkerSetDef {
        name: "SIMI (German descriptions)",
        source: "SIMI Motion's German point descriptions, as in the c3d.org sample files",
        sided: &[
            (WristJoint, &["handgelenk", "handgel"]),
            (ShoulderJoint, &["schulter"]),
            (HipJoint, &["hüfte", "huefte", "hufte"]),
            (AnkleJoint, &["knöchel", "knoechel", "osg", "sprunggelenk"]),
            (ElbowJoint, &["ellenbogen", "ellenb", "ellbogen"]),
            (
                Other,
                &[
                    "knie", "ferse", "fußspitze", "fusspitze",
                    "fingerspitze", "hand",
                ],
            ),
        ],
        unsided: &[(Other, &["kopf", "brustkorb"])],
    },
    MarkerSetDef {
        name: "generic joint names",
        source: "handstand's own names and common abbreviations (joint, wrist/WRI/WRS, GTR)",
        sided: &[
            (WristJoint, &["wristjoint", "wjc"]),
            (ShoulderJoint, &["shoulderjoint", "sjc"]),
            (HipJoint, &["hipjoint"]),
            (AnkleJoint, &["anklejoint", "ajc"]),
            (ElbowJoint, &["elbowjoint", "ejc"]),
            (WristMarker, &["wri", "wrs", "wra", "wrb"]),
            (Acromion, &["sho", "acromion"]),
            (Trochanter, &["gtr", "trochanter"]),
            (LateralMalleolus, &["ank", "malleolus", "lmal"]),
        ],
        unsided: &[],
    },
];

/// Side words, normalized.
pub fn side_words(left: bool) -> &'static [&'static str] {
    if left {
        &["l", "left", "li", "links"]
    } else {
        &["r", "right", "re", "rechts"]
    }
}

/// Whether the normalized name `n` is `word` with a side word of `left` before or after it.
pub fn is_sided(n: &str, word: &str, left: bool) -> bool {
    side_words(left).iter().any(|s| {
        n.strip_prefix(s).is_some_and(|rest| rest == word)
            || n.strip_suffix(s).is_some_and(|rest| rest == word)
    })
}

impl MarkerSetDef {
    /// The words of a sided landmark.
    pub fn words(&self, landmark: Landmark) -> impl Iterator<Item = &'static str> + '_ {
        self.sided
            .iter()
            .filter(move |(l, _)| *l == landmark)
            .flat_map(|(_, w)| w.iter().copied())
    }

    /// The names of an unsided landmark.
    pub fn unsided_names(&self, landmark: Landmark) -> impl Iterator<Item = &'static str> + '_ {
        self.unsided
            .iter()
            .filter(move |(l, _)| *l == landmark)
            .flat_map(|(_, w)| w.iter().copied())
    }

    /// How many of the (normalized) names are this set's: its evidence in a file.
    pub fn hits(&self, names: &[String]) -> usize {
        names
            .iter()
            .filter(|n| {
                self.sided.iter().any(|(_, words)| {
                    words
                        .iter()
                        .any(|w| is_sided(n, w, true) || is_sided(n, w, false))
                }) || self
                    .unsided
                    .iter()
                    .any(|(_, words)| words.contains(&n.as_str()))
            })
            .count()
    }
}

/// The set whose names the file holds most of (ties: the earlier in `MARKER_SETS`), if any.
pub fn recognise(names: &[String]) -> Option<&'static MarkerSetDef> {
    MARKER_SETS
        .iter()
        .map(|set| (set, set.hits(names)))
        .filter(|&(_, h)| h > 0)
        .fold(None, |best, (set, h)| match best {
            Some((_, b)) if b >= h => best,
            _ => Some((set, h)),
        })
        .map(|(set, _)| set)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names(list: &[&str]) -> Vec<String> {
        list.iter()
            .map(|n| crate::formats::markers::normalize(n))
            .collect()
    }

    #[test]
    fn each_set_is_recognised_from_its_own_names() {
        for (file, want) in [
            (
                &[
                    "Matt:RASI",
                    "Matt:LASI",
                    "Matt:SACR",
                    "Matt:RSHO",
                    "Matt:RWRA",
                    "Matt:RWRB",
                    "Matt:RANK",
                    "Matt:C7",
                ][..],
                "Plug-in Gait full body",
            ),
            (
                &["C7", "CLAV", "RSHO", "RELB", "RWRA", "RWRB", "RFIN"][..],
                "Plug-in Gait upper body",
            ),
            (
                &[
                    "RASI", "LASI", "SACR", "RTHI", "RKNE", "RTIB", "RANK", "RHEE", "RTOE",
                ][..],
                "Helen Hayes / Davis lower body",
            ),
            (
                &[
                    "R.ASIS",
                    "L.ASIS",
                    "R.PSIS",
                    "L.PSIS",
                    "R.Shoulder",
                    "R.Wrist",
                    "R.Ankle",
                    "R.Knee",
                ][..],
                "Codamotion",
            ),
            (
                &[
                    "RIAS", "LIAS", "RIPS", "LIPS", "RSAE", "RUSP", "RRSP", "RFAL", "RTAM",
                ][..],
                "Qualisys sports (anatomical landmarks)",
            ),
            (
                &[
                    "r_shoulder_study",
                    "r_lwrist_study",
                    "r_mwrist_study",
                    "RHJC_study",
                    "r_ankle_study",
                ][..],
                "OpenCap / Pose2Sim (_study markers)",
            ),
            (
                &[
                    "Nose",
                    "Neck",
                    "RShoulder",
                    "RWrist",
                    "MidHip",
                    "RHip",
                    "Lknee",
                    "RAnkle",
                    "LBigToe",
                ][..],
                "OpenPose BODY_25 / COCO / HALPE_26 keypoints",
            ),
            (
                &[
                    "nose",
                    "right_shoulder",
                    "right_wrist",
                    "right_hip",
                    "right_ankle",
                    "right_foot_index",
                    "left_pinky",
                ][..],
                "MediaPipe BlazePose keypoints",
            ),
            (
                &[
                    "re. Schulter",
                    "re. Handgel",
                    "re. Hüfte",
                    "re. OSG",
                    "Kopf",
                ][..],
                "SIMI (German descriptions)",
            ),
            (
                &["RWRI", "RSHO", "RASI", "LASI", "V.Sacral", "RANK", "RKNE"][..],
                "Motion Analysis (Helen Hayes)",
            ),
        ] {
            assert_eq!(
                recognise(&names(file)).map(|s| s.name),
                Some(want),
                "{file:?}"
            );
        }
        assert!(recognise(&names(&["Marker1", "Marker2"])).is_none());
    }

    #[test]
    fn side_words_go_before_or_after_and_never_inside() {
        assert!(is_sided("rwra", "wra", false));
        assert!(is_sided("schulterre", "schulter", false));
        assert!(is_sided("leftwrist", "wrist", true));
        assert!(!is_sided("rwra", "wra", true));
        assert!(!is_sided("wra", "wra", false));
        assert!(!is_sided("rxwra", "wra", false));
    }
}
