//! Segment parameters: the three links of the model, the anthropometric tables they come
//! from, and their scaling to a subject (docs/MODEL.md §3).
//!
//! Each link is described by its mass `m`, length `l`, the distance `r` of its centre of mass
//! from the chain-proximal end (wrist for the arms, shoulder for the trunk, hip for the legs)
//! and its moment of inertia `I` about its own centre of mass. A table gives these as
//! fractions: `m = f_m M`, `r = f_r l`, `I = m (f_k l)²` with `f_k` the radius of gyration
//! about the centre of mass as a fraction of the link length.
//!
//! docs/SEGMENTS.md describes every table: the rows it takes from its source, where their
//! endpoints lie on the links, how they are lumped into the three links, and the assumptions.

use std::fmt;

mod partition;
pub use partition::{chain_table, ChainTable, PartitionError, CHAIN_JOINTS};

/// The three links, in chain order from the bar.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum LinkId {
    Arms,
    Trunk,
    Legs,
}

impl LinkId {
    pub const ALL: [LinkId; 3] = [LinkId::Arms, LinkId::Trunk, LinkId::Legs];

    pub fn index(self) -> usize {
        self as usize
    }

    /// The key a subject file and the outputs use for this link.
    pub fn key(self) -> &'static str {
        match self {
            LinkId::Arms => "arms",
            LinkId::Trunk => "trunk",
            LinkId::Legs => "legs",
        }
    }

    /// The joint at the link's chain-proximal end.
    pub fn proximal_joint(self) -> &'static str {
        match self {
            LinkId::Arms => "wrist",
            LinkId::Trunk => "shoulder",
            LinkId::Legs => "hip",
        }
    }

    /// The joint at the link's distal end.
    pub fn distal_joint(self) -> &'static str {
        match self {
            LinkId::Arms => "shoulder",
            LinkId::Trunk => "hip",
            LinkId::Legs => "ankle",
        }
    }

    /// The subject-file key of the link's CM distance from its proximal joint, e.g.
    /// `legs.com_from_hip_m`.
    pub fn com_key(self) -> String {
        format!("{}.com_from_{}_m", self.key(), self.proximal_joint())
    }
}

/// One rigid link of the model, in SI units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Link {
    pub mass_kg: f64,
    pub length_m: f64,
    /// Distance of the link's centre of mass from its chain-proximal end, along the link.
    pub com_m: f64,
    /// Moment of inertia about the link's own centre of mass, about the medio-lateral axis.
    pub inertia_kgm2: f64,
}

impl Link {
    /// Centre-of-mass location as a fraction of the link length from the proximal end.
    pub fn com_fraction(&self) -> f64 {
        self.com_m / self.length_m
    }
}

/// The three links of a subject: arms (wrist to shoulder), trunk with head and neck
/// (shoulder to hip), legs (hip to ankle).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodyModel {
    pub links: [Link; 3],
}

impl BodyModel {
    pub fn link(&self, id: LinkId) -> &Link {
        &self.links[id.index()]
    }

    pub fn total_mass_kg(&self) -> f64 {
        self.links.iter().map(|l| l.mass_kg).sum()
    }
}

/// Fractions that describe one link in an anthropometric table.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinkFractions {
    /// Link mass / body mass.
    pub mass: f64,
    /// CM distance from the chain-proximal end / link length.
    pub com: f64,
    /// Radius of gyration about the CM / link length.
    pub gyration: f64,
}

/// An anthropometric table for the three links.
#[derive(Clone, Debug, PartialEq)]
pub struct SegmentTable {
    /// The name a subject file uses to select the table.
    pub name: &'static str,
    /// Where the numbers come from.
    pub source: &'static str,
    pub links: [LinkFractions; 3],
}

/// Dempster (1955) as tabulated by Winter (2009), Table 4.1, lumped into the three links of
/// docs/MODEL.md §3: 2 x total arm (hand included), trunk-head-neck, 2 x total leg (foot included);
/// docs/SEGMENTS.md gives the rows and their endpoints.
pub fn dempster() -> SegmentTable {
    SegmentTable {
        name: "dempster",
        source: "Dempster (1955), WADC TR 55-159, as tabulated by Winter (2009), Biomechanics and Motor Control of Human Movement, 4th ed., Table 4.1",
        links: [
            LinkFractions { mass: 0.100, com: 0.470, gyration: 0.368 },
            LinkFractions { mass: 0.578, com: 0.340, gyration: 0.503 },
            LinkFractions { mass: 0.322, com: 0.447, gyration: 0.326 },
        ],
    }
}

/// A segment of an anthropometric table placed along a link: its mass fraction of the body,
/// its length, the position of its CM along the link, and its radius of gyration.
#[derive(Clone, Copy, Debug)]
pub struct PlacedSegment {
    pub mass_fraction: f64,
    /// Distance of the segment's CM from the link's proximal end, metres (may be negative:
    /// the head lies beyond the shoulder end of the trunk link).
    pub com_from_link_start_m: f64,
    /// Radius of gyration about the segment's own CM, metres.
    pub gyration_m: f64,
}

/// Combines collinear segments into one link of length `link_length_m`:
/// `m = sum m_j`, `r = sum m_j r_j / m`, `I = sum m_j (k_j² + (r_j - r)²)` (parallel axes),
/// then expresses the result as table fractions.
pub fn compose_link(parts: &[PlacedSegment], link_length_m: f64) -> LinkFractions {
    let mass: f64 = parts.iter().map(|p| p.mass_fraction).sum();
    let com = parts
        .iter()
        .map(|p| p.mass_fraction * p.com_from_link_start_m)
        .sum::<f64>()
        / mass;
    let inertia: f64 = parts
        .iter()
        .map(|p| p.mass_fraction * (p.gyration_m.powi(2) + (p.com_from_link_start_m - com).powi(2)))
        .sum();
    LinkFractions {
        mass,
        com: com / link_length_m,
        gyration: (inertia / mass).sqrt() / link_length_m,
    }
}

/// One row of de Leva (1996), Table 4: mass %, CM % of the length from the row's first
/// ("origin") landmark, radius of gyration % about the transverse (medio-lateral) axis, mean
/// length in mm.
struct DeLevaSegment {
    mass_pct: f64,
    com_pct: f64,
    transverse_gyration_pct: f64,
    length_mm: f64,
}

impl DeLevaSegment {
    fn mass_fraction(&self) -> f64 {
        self.mass_pct / 100.0
    }

    fn length_m(&self) -> f64 {
        self.length_mm / 1000.0
    }

    /// CM distance from the origin, metres.
    fn com_from_origin_m(&self) -> f64 {
        self.com_pct / 100.0 * self.length_m()
    }

    fn gyration_m(&self) -> f64 {
        self.transverse_gyration_pct / 100.0 * self.length_m()
    }
}

/// The de Leva rows of one sex that the links are made of (docs/SEGMENTS.md).
struct DeLevaSex {
    /// VERT-CERV: vertex to cervicale.
    head: DeLevaSegment,
    /// CERV-MIDH: cervicale to mid-hip (between the hip joint centres); the cervicale is taken
    /// at the shoulder joints.
    trunk: DeLevaSegment,
    /// SJC-EJC.
    upper_arm: DeLevaSegment,
    /// EJC-WJC.
    forearm: DeLevaSegment,
    /// WJC-MET3.
    hand: DeLevaSegment,
    /// HJC-KJC.
    thigh: DeLevaSegment,
    /// KJC-AJC: ends at the ankle joint centre, where the leg link ends.
    shank: DeLevaSegment,
    /// HEEL-TTIP.
    foot: DeLevaSegment,
}

fn seg(mass_pct: f64, com_pct: f64, transverse_gyration_pct: f64, length_mm: f64) -> DeLevaSegment {
    DeLevaSegment {
        mass_pct,
        com_pct,
        transverse_gyration_pct,
        length_mm,
    }
}

/// Lumps de Leva's segments into the model's three links (docs/SEGMENTS.md gives the reasons):
/// - arms from the wrist: hand (CM at the wrist), forearm, upper arm; two of each;
/// - trunk from the shoulder to the hips: the CERV-MIDH trunk with the cervicale taken at the
///   shoulder joints, and the head beyond it, its CM `(1 - f)` of its length beyond the
///   cervicale (the cervicale lies 88 mm, female 117 mm, above the mid-shoulder point: a
///   known limitation, docs/SEGMENTS.md);
/// - legs from the hip: thigh, shank to the ankle joint centre, foot (CM at the ankle); two
///   of each.
///
/// Lengths are de Leva's means, so each link's fractions keep his proportions; the radius of
/// gyration is the transverse column, about the medio-lateral axis, the axis of rotation of a
/// sagittal-plane model.
fn de_leva_links(s: &DeLevaSex) -> [LinkFractions; 3] {
    let spans = [(0, 2), (2, 3), (3, 5)];
    let links = partition::de_leva_partition(s, &spans);
    [links[0], links[1], links[2]]
}

const DE_LEVA_SOURCE_PREFIX: &str = "de Leva (1996), Adjustments to Zatsiorsky-Seluyanov's segment inertia parameters, J. Biomech. 29(9):1223-1230, Table 4 (trunk CERV-MIDH with the cervicale at the shoulder, head VERT-CERV, shank KJC-AJC, transverse radii), lumped into three links as docs/SEGMENTS.md describes";

fn de_leva_male_segments() -> DeLevaSex {
    DeLevaSex {
        head: seg(6.94, 50.02, 31.5, 242.9),
        trunk: seg(43.46, 51.38, 30.6, 603.3),
        upper_arm: seg(2.71, 57.72, 26.9, 281.7),
        forearm: seg(1.62, 45.74, 26.5, 268.9),
        hand: seg(0.61, 79.00, 51.3, 86.2),
        thigh: seg(14.16, 40.95, 32.9, 422.2),
        shank: seg(4.33, 43.95, 24.6, 440.3),
        foot: seg(1.37, 44.15, 24.5, 258.1),
    }
}

fn de_leva_female_segments() -> DeLevaSex {
    DeLevaSex {
        head: seg(6.68, 48.41, 29.5, 243.7),
        trunk: seg(42.57, 49.64, 29.2, 614.8),
        upper_arm: seg(2.55, 57.54, 26.0, 275.1),
        forearm: seg(1.38, 45.59, 25.7, 264.3),
        hand: seg(0.56, 74.74, 45.4, 78.0),
        thigh: seg(14.78, 36.12, 36.4, 368.5),
        shank: seg(4.81, 43.52, 26.3, 438.6),
        foot: seg(1.29, 40.14, 27.9, 228.3),
    }
}

/// de Leva (1996), male (docs/SEGMENTS.md).
pub fn de_leva_male() -> SegmentTable {
    SegmentTable {
        name: "de_leva_male",
        source: DE_LEVA_SOURCE_PREFIX,
        links: de_leva_links(&de_leva_male_segments()),
    }
}

/// de Leva (1996), female (docs/SEGMENTS.md).
pub fn de_leva_female() -> SegmentTable {
    SegmentTable {
        name: "de_leva_female",
        source: DE_LEVA_SOURCE_PREFIX,
        links: de_leva_links(&de_leva_female_segments()),
    }
}

/// The names `table_by_name` accepts.
pub const TABLE_NAMES: [&str; 3] = ["dempster", "de_leva_male", "de_leva_female"];

pub fn table_by_name(name: &str) -> Option<SegmentTable> {
    match name {
        "dempster" => Some(dempster()),
        "de_leva_male" => Some(de_leva_male()),
        "de_leva_female" => Some(de_leva_female()),
        _ => None,
    }
}

/// What a subject file may say about one link; anything left `None` comes from the table.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LinkOverrides {
    pub length_m: Option<f64>,
    pub mass_kg: Option<f64>,
    pub com_m: Option<f64>,
    pub inertia_kgm2: Option<f64>,
}

/// A gymnast: body mass, the table to scale, and per-link overrides.
#[derive(Clone, Debug, PartialEq)]
pub struct Subject {
    pub mass_kg: f64,
    pub table: SegmentTable,
    pub overrides: [LinkOverrides; 3],
}

/// Why a subject's link parameters are unusable. Each names the subject-file key at fault.
#[derive(Clone, Debug, PartialEq)]
pub enum SegmentError {
    /// `what` names the parameter, e.g. `mass_kg` or `trunk.length_m`.
    NotPositive { what: String, value: f64 },
    /// The CM distance of `link` from its proximal joint does not lie strictly between the
    /// link's ends: a rigid link's CM lies on the link (docs/MODEL.md §3).
    ComOutsideLink {
        link: LinkId,
        com_m: f64,
        length_m: f64,
    },
    /// The link masses the subject gives add up to more than the body mass; `link` is the
    /// one whose mass tips the sum over.
    MassesExceedBody {
        link: LinkId,
        given_kg: f64,
        body_kg: f64,
    },
}

/// A length for a message: at most four decimals, no trailing zeros (0.92, 0.9200 -> 0.92).
fn short(x: f64) -> String {
    let s = format!("{x:.4}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

impl SegmentError {
    /// The subject-file key at fault, e.g. `legs.com_from_hip_m`.
    pub fn key(&self) -> String {
        match self {
            SegmentError::NotPositive { what, .. } => what.clone(),
            SegmentError::ComOutsideLink { link, .. } => link.com_key(),
            SegmentError::MassesExceedBody { link, .. } => format!("{}.mass_kg", link.key()),
        }
    }

    /// What is wrong with the key's value, without the key.
    pub fn problem(&self) -> String {
        match self {
            SegmentError::NotPositive { value, .. } => {
                format!("must be a positive number (got {value})")
            }
            SegmentError::ComOutsideLink {
                link,
                com_m,
                length_m,
            } => format!(
                "{} m lies outside the {} m {} link: its CM must lie between the {} (0 m) and the {} ({} m)",
                short(*com_m),
                short(*length_m),
                link.key(),
                link.proximal_joint(),
                link.distal_joint(),
                short(*length_m)
            ),
            SegmentError::MassesExceedBody {
                given_kg, body_kg, ..
            } => format!(
                "the link masses given add up to {given_kg} kg, more than the body mass (mass_kg = {body_kg} kg)"
            ),
        }
    }
}

impl fmt::Display for SegmentError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "key '{}': {}", self.key(), self.problem())
    }
}

impl std::error::Error for SegmentError {}

fn positive(what: String, value: f64) -> Result<f64, SegmentError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(SegmentError::NotPositive { what, value })
    }
}

/// `com_m` if it lies strictly inside a link of `length_m` (NaN does not).
fn com_inside(link: LinkId, com_m: f64, length_m: f64) -> Result<f64, SegmentError> {
    if com_m > 0.0 && com_m < length_m {
        Ok(com_m)
    } else {
        Err(SegmentError::ComOutsideLink {
            link,
            com_m,
            length_m,
        })
    }
}

/// Relative slack of the mass check, for link masses that add up to the body mass but for
/// rounding.
const MASS_SUM_TOLERANCE: f64 = 1e-9;

impl Subject {
    pub fn new(mass_kg: f64, table: SegmentTable) -> Self {
        Subject {
            mass_kg,
            table,
            overrides: [LinkOverrides::default(); 3],
        }
    }

    /// Checks what the subject says on its own, before the trial's link lengths are known:
    /// the body mass and every override positive and finite (an inertia below what the
    /// link's shape allows is accepted: only zero or less is impossible); a CM distance
    /// strictly inside its link where the subject gives the link's length too (positive
    /// otherwise; `body_model` checks it against the measured length); and the link masses
    /// given no more than the body mass in total.
    pub fn check(&self) -> Result<(), SegmentError> {
        positive("mass_kg".into(), self.mass_kg)?;
        let mut given_kg = 0.0;
        for id in LinkId::ALL {
            let o = &self.overrides[id.index()];
            let key = |k: &str| format!("{}.{k}", id.key());
            if let Some(l) = o.length_m {
                positive(key("length_m"), l)?;
            }
            if let Some(m) = o.mass_kg {
                given_kg += positive(key("mass_kg"), m)?;
                if given_kg > self.mass_kg * (1.0 + MASS_SUM_TOLERANCE) {
                    return Err(SegmentError::MassesExceedBody {
                        link: id,
                        given_kg,
                        body_kg: self.mass_kg,
                    });
                }
            }
            if let Some(i) = o.inertia_kgm2 {
                positive(key("inertia_kgm2"), i)?;
            }
            match (o.com_m, o.length_m) {
                (Some(c), Some(l)) => com_inside(id, c, l).map(drop)?,
                (Some(c), None) => positive(id.com_key(), c).map(drop)?,
                (None, _) => {}
            }
        }
        Ok(())
    }

    /// Scales the table to this subject. `lengths_m` are the link lengths measured from the
    /// data (used where the subject gives none). A mass override keeps the table's radius of
    /// gyration unless the inertia is overridden too. Fails as `check` does, and where a CM
    /// distance the subject gives lies outside the measured link.
    pub fn body_model(&self, lengths_m: [f64; 3]) -> Result<BodyModel, SegmentError> {
        self.check()?;
        let mut links = [Link {
            mass_kg: 0.0,
            length_m: 0.0,
            com_m: 0.0,
            inertia_kgm2: 0.0,
        }; 3];
        for id in LinkId::ALL {
            let i = id.index();
            let (o, f) = (&self.overrides[i], &self.table.links[i]);
            let key = |k: &str| format!("{}.{k}", id.key());
            let length_m = positive(key("length_m"), o.length_m.unwrap_or(lengths_m[i]))?;
            let mass_kg = positive(key("mass_kg"), o.mass_kg.unwrap_or(f.mass * self.mass_kg))?;
            let com_m = com_inside(id, o.com_m.unwrap_or(f.com * length_m), length_m)?;
            let inertia_kgm2 = positive(
                key("inertia_kgm2"),
                o.inertia_kgm2
                    .unwrap_or(mass_kg * (f.gyration * length_m).powi(2)),
            )?;
            links[i] = Link {
                mass_kg,
                length_m,
                com_m,
                inertia_kgm2,
            };
        }
        Ok(BodyModel { links })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_table_sums_to_the_body_mass() {
        for name in TABLE_NAMES {
            let t = table_by_name(name).unwrap();
            let sum: f64 = t.links.iter().map(|l| l.mass).sum();
            assert!((sum - 1.0).abs() < 1e-12, "{name}: {sum}");
            assert_eq!(t.name, name);
        }
    }

    #[test]
    fn composing_one_segment_returns_it() {
        let f = compose_link(
            &[PlacedSegment {
                mass_fraction: 0.3,
                com_from_link_start_m: 0.2,
                gyration_m: 0.1,
            }],
            0.5,
        );
        assert!(
            (f.mass - 0.3).abs() < 1e-15
                && (f.com - 0.4).abs() < 1e-15
                && (f.gyration - 0.2).abs() < 1e-15
        );
    }

    #[test]
    fn composing_two_point_masses_uses_parallel_axes() {
        // Two equal point masses 1 m apart: CM midway, radius of gyration 0.5 m.
        let p = |r| PlacedSegment {
            mass_fraction: 0.5,
            com_from_link_start_m: r,
            gyration_m: 0.0,
        };
        let f = compose_link(&[p(0.0), p(1.0)], 1.0);
        assert!((f.com - 0.5).abs() < 1e-15 && (f.gyration - 0.5).abs() < 1e-15);
    }

    #[test]
    fn de_leva_percentages_cover_the_whole_body() {
        // Head, trunk, two arms and two legs are the whole body: de Leva's masses sum to 100 %
        // up to his rounding (0.05 %). A mistyped entry breaks this.
        for s in [de_leva_male_segments(), de_leva_female_segments()] {
            let paired = s.upper_arm.mass_pct
                + s.forearm.mass_pct
                + s.hand.mass_pct
                + s.thigh.mass_pct
                + s.shank.mass_pct
                + s.foot.mass_pct;
            let total = s.head.mass_pct + s.trunk.mass_pct + 2.0 * paired;
            assert!((total - 100.0).abs() < 0.05, "{total}");
        }
    }

    /// The de Leva rows the code uses, named as the fixture names them.
    fn de_leva_rows_used(s: &DeLevaSex) -> [(&'static str, &DeLevaSegment); 8] {
        [
            ("head VERT-CERV", &s.head),
            ("trunk CERV-MIDH", &s.trunk),
            ("upper_arm SJC-EJC", &s.upper_arm),
            ("forearm EJC-WJC", &s.forearm),
            ("hand WJC-MET3", &s.hand),
            ("thigh HJC-KJC", &s.thigh),
            ("shank KJC-AJC", &s.shank),
            ("foot HEEL-TTIP", &s.foot),
        ]
    }

    #[test]
    fn de_leva_rows_are_the_published_ones() {
        // tools/make_segment_fixture.py transcribes de Leva's Table 4 and checks its rows
        // against each other (tests/segment_tables.rs repeats the checks).
        let fixture = include_str!("../tests/fixtures/segment_tables.csv");
        // [mass %, CM %, transverse radius %, length mm] of a row "segment ORIGIN-OTHER".
        let published = |sex: &str, row: &str| -> [f64; 4] {
            fixture
                .lines()
                .filter_map(|l| l.strip_prefix("de_leva,"))
                .map(|l| l.split(',').collect::<Vec<_>>())
                .find(|f| f[0] == sex && format!("{} {}-{}", f[1], f[2], f[3]) == row)
                .map(|f| [5, 6, 7, 4].map(|i| f[i].parse().unwrap()))
                .unwrap_or_else(|| panic!("{sex} {row} is not in the fixture"))
        };
        for (sex, s) in [
            ("male", de_leva_male_segments()),
            ("female", de_leva_female_segments()),
        ] {
            for (row, x) in de_leva_rows_used(&s) {
                let code = [
                    x.mass_pct,
                    x.com_pct,
                    x.transverse_gyration_pct,
                    x.length_mm,
                ];
                assert_eq!(code, published(sex, row), "{sex} {row}");
            }
        }
    }

    #[test]
    fn de_leva_male_trunk_by_hand() {
        // From the rows the code does not use, which locate the same points (de Leva 1996,
        // Table 4, male), with the cervicale at the shoulder: the vertex is 242.9 mm beyond it
        // (VERT-CERV length) and the head's CM 0.5976 x 203.3 mm below the vertex (VERT-MIDG
        // head), radius 0.376 x 203.3 mm; the trunk's CM is (1 - 0.4310) x 515.5 mm above the
        // hips (MIDS-MIDH trunk), radius 0.358 x 515.5 mm, and the cervicale 603.3 mm above them.
        let cervicale_to_hip = 603.3;
        let (mh, xh, kh): (f64, f64, f64) = (6.94, -(242.9 - 0.5976 * 203.3), 0.376 * 203.3);
        let (mt, xt, kt): (f64, f64, f64) = (
            43.46,
            cervicale_to_hip - (1.0 - 0.4310) * 515.5,
            0.358 * 515.5,
        );
        let x = (mh * xh + mt * xt) / (mh + mt);
        let k = ((mh * (kh * kh + (xh - x) * (xh - x)) + mt * (kt * kt + (xt - x) * (xt - x)))
            / (mh + mt))
            .sqrt();
        // x = 250.6 mm below the shoulder, k = 228.6 mm. The two routes to a point agree to
        // 0.1 mm (rounding), 2e-4 of the trunk.
        assert!(
            (x - 250.58).abs() < 0.01 && (k - 228.63).abs() < 0.01,
            "{x} {k}"
        );
        let trunk = de_leva_male().links[1];
        assert!(
            (trunk.com - x / cervicale_to_hip).abs() < 2e-4,
            "{}",
            trunk.com
        );
        assert!(
            (trunk.gyration - k / cervicale_to_hip).abs() < 2e-4,
            "{}",
            trunk.gyration
        );
    }

    #[test]
    fn scaling_follows_the_table_and_overrides() {
        let mut s = Subject::new(70.0, dempster());
        let m = s.body_model([0.6, 0.55, 0.9]).unwrap();
        assert!((m.links[1].mass_kg - 0.578 * 70.0).abs() < 1e-12);
        assert!((m.links[2].com_m - 0.447 * 0.9).abs() < 1e-12);
        assert!((m.links[0].inertia_kgm2 - 7.0 * (0.368f64 * 0.6).powi(2)).abs() < 1e-12);
        s.overrides[2] = LinkOverrides {
            length_m: Some(1.0),
            mass_kg: Some(20.0),
            ..Default::default()
        };
        let m = s.body_model([0.6, 0.55, 0.9]).unwrap();
        assert_eq!(m.links[2].length_m, 1.0);
        assert!((m.links[2].inertia_kgm2 - 20.0 * 0.326f64.powi(2)).abs() < 1e-12);
        s.overrides[1].length_m = Some(0.0);
        assert_eq!(
            s.body_model([0.6, 0.55, 0.9]).unwrap_err(),
            SegmentError::NotPositive {
                what: "trunk.length_m".into(),
                value: 0.0
            }
        );
    }

    fn with_legs(o: LinkOverrides) -> Subject {
        let mut s = Subject::new(68.0, dempster());
        s.overrides[2] = o;
        s
    }

    #[test]
    fn a_cm_outside_its_link_names_the_key() {
        // Length from the trial: known only when the model is built.
        let s = with_legs(LinkOverrides {
            com_m: Some(2.0),
            ..Default::default()
        });
        assert_eq!(s.check(), Ok(()));
        let e = s.body_model([0.6, 0.55, 0.92]).unwrap_err();
        assert_eq!(
            e.to_string(),
            "key 'legs.com_from_hip_m': 2 m lies outside the 0.92 m legs link: its CM must lie between the hip (0 m) and the ankle (0.92 m)"
        );
        // Length from the subject: known at once.
        let s = with_legs(LinkOverrides {
            length_m: Some(0.9),
            com_m: Some(0.9),
            ..Default::default()
        });
        assert_eq!(
            s.check().unwrap_err(),
            SegmentError::ComOutsideLink {
                link: LinkId::Legs,
                com_m: 0.9,
                length_m: 0.9
            }
        );
        // At the joint, or not a number, is outside too; just inside is used as given.
        for c in [0.0, f64::NAN] {
            let e = with_legs(LinkOverrides {
                length_m: Some(0.9),
                com_m: Some(c),
                ..Default::default()
            })
            .check()
            .unwrap_err();
            assert_eq!(e.key(), "legs.com_from_hip_m");
        }
        let m = with_legs(LinkOverrides {
            com_m: Some(0.899),
            ..Default::default()
        })
        .body_model([0.6, 0.55, 0.9])
        .unwrap();
        assert_eq!(m.links[2].com_m, 0.899);
        let mut s = Subject::new(68.0, dempster());
        s.overrides[0].com_m = Some(-0.1);
        assert_eq!(
            s.check().unwrap_err().to_string(),
            "key 'arms.com_from_wrist_m': must be a positive number (got -0.1)"
        );
    }

    #[test]
    fn inertia_and_mass_must_be_positive_and_finite() {
        for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            let e = with_legs(LinkOverrides {
                inertia_kgm2: Some(bad),
                ..Default::default()
            })
            .check()
            .unwrap_err();
            assert_eq!(
                e.to_string(),
                format!("key 'legs.inertia_kgm2': must be a positive number (got {bad})")
            );
            let e = with_legs(LinkOverrides {
                mass_kg: Some(bad),
                ..Default::default()
            })
            .check()
            .unwrap_err();
            assert_eq!(e.key(), "legs.mass_kg");
        }
        // Smaller than any real leg's, but not impossible to compute with: kept as given.
        let m = with_legs(LinkOverrides {
            inertia_kgm2: Some(1e-6),
            ..Default::default()
        })
        .body_model([0.6, 0.55, 0.9])
        .unwrap();
        assert_eq!(m.links[2].inertia_kgm2, 1e-6);
    }

    #[test]
    fn link_masses_given_may_not_exceed_the_body_mass() {
        let mut s = Subject::new(68.0, dempster());
        s.overrides[0].mass_kg = Some(6.8);
        s.overrides[1].mass_kg = Some(39.3);
        s.overrides[2].mass_kg = Some(21.9);
        // 6.8 + 39.3 + 21.9 is 68 but for rounding.
        assert_eq!(s.check(), Ok(()));
        s.overrides[2].mass_kg = Some(30.0);
        let e = s.check().unwrap_err();
        assert_eq!(
            e.to_string(),
            "key 'legs.mass_kg': the link masses given add up to 76.1 kg, more than the body mass (mass_kg = 68 kg)"
        );
        s.overrides[1].mass_kg = None;
        assert_eq!(s.check(), Ok(()));
        assert!(s.body_model([0.6, 0.55, 0.9]).is_ok());
    }
}
