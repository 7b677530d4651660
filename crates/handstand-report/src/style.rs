//! One visual language for every figure and the explorer, so that a line means the same
//! thing everywhere: a colour and a marker shape per press, a line style per kind of curve
//! (film, simulation, hip variant, optimal), and a line weight with a marker fill per segment
//! (trunk, legs). Styles and markers keep the figures readable in greyscale.

use crate::svg::{LegendItem, Marker, Shape, Stroke, PALETTE};
use crate::StudiedPress;

/// Marker shapes in the order presses take them.
const SHAPES: [Shape; 5] = [
    Shape::Circle,
    Shape::Square,
    Shape::Triangle,
    Shape::Diamond,
    Shape::TriangleDown,
];

/// How one press is drawn in every figure.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Look {
    pub color: &'static str,
    pub shape: Shape,
}

/// The look of the `index`-th press of a study.
pub fn look_at(index: usize) -> Look {
    Look {
        color: PALETTE[index % PALETTE.len()],
        shape: SHAPES[index % SHAPES.len()],
    }
}

/// The look of press `p`, by its place in the study (so a press keeps its colour in figures
/// that show only some presses).
pub fn look(presses: &[StudiedPress], p: &StudiedPress) -> Look {
    look_at(presses.iter().position(|q| q.id == p.id).unwrap_or(0))
}

/// What a curve shows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    Film,
    Simulation,
    /// The `n`-th simulation with a deeper pike at GHJF.
    HipVariant(usize),
    /// A press the optimizer chose (least effort, or least utilisation of capacity).
    Optimal,
    /// The wrist angle that would put the CM above the wrist (Figure 5).
    Required,
}

impl Kind {
    /// Every line style the figures use, as the key lists them (two hip variants: the
    /// styles alternate beyond).
    pub const KEYED: [Kind; 6] = [
        Kind::Film,
        Kind::Simulation,
        Kind::HipVariant(0),
        Kind::HipVariant(1),
        Kind::Optimal,
        Kind::Required,
    ];

    pub fn stroke(self) -> Stroke {
        match self {
            Kind::Film => Stroke::Solid,
            Kind::Simulation => Stroke::Dashed,
            Kind::HipVariant(n) if n % 2 == 0 => Stroke::Dotted,
            Kind::HipVariant(_) => Stroke::SparseDotted,
            Kind::Optimal => Stroke::DashDot,
            Kind::Required => Stroke::DashDotDot,
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Kind::Film => "film",
            Kind::Simulation => "simulation",
            Kind::HipVariant(n) if n % 2 == 0 => "deeper pike (1st variant)",
            Kind::HipVariant(_) => "deeper pike (2nd variant)",
            Kind::Optimal => "optimized press",
            Kind::Required => "required for balance",
        }
    }
}

/// Which body segment a curve belongs to, where a figure shows both.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Segment {
    Trunk,
    Legs,
}

impl Segment {
    /// Line width: the trunk heavier than the legs.
    pub fn width(self) -> f64 {
        match self {
            Segment::Trunk => 2.6,
            Segment::Legs => 1.3,
        }
    }

    /// The press's marker, filled for the trunk and open for the legs.
    pub fn marker(self, look: Look) -> Marker {
        Marker {
            shape: look.shape,
            filled: self == Segment::Trunk,
        }
    }
}

/// The key printed once above the figures: every press's colour and marker, every kind's
/// line style, the segment encoding and the GHJF ring.
pub fn key(presses: &[StudiedPress]) -> Vec<LegendItem> {
    let grey = "#444444";
    let mut items: Vec<LegendItem> = presses
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let l = look_at(i);
            LegendItem::line(p.label.clone(), l.color, Stroke::Solid, 2.0)
                .with_marker(Marker::filled(l.shape))
        })
        .collect();
    items.extend(Kind::KEYED.map(|k| LegendItem::line(k.name(), grey, k.stroke(), 1.8)));
    items.push(
        LegendItem::line("trunk", grey, Stroke::Solid, Segment::Trunk.width())
            .with_marker(Segment::Trunk.marker(look_at(0))),
    );
    items.push(
        LegendItem::line("legs", grey, Stroke::Solid, Segment::Legs.width())
            .with_marker(Segment::Legs.marker(look_at(0))),
    );
    items.push(LegendItem::ghjf());
    items
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_kind_has_its_own_line_style() {
        let kinds = Kind::KEYED;
        for (i, a) in kinds.iter().enumerate() {
            for b in &kinds[i + 1..] {
                assert_ne!(a.stroke(), b.stroke(), "{a:?} and {b:?}");
            }
        }
        assert_eq!(Kind::Film.stroke(), Stroke::Solid);
        assert_eq!(Kind::HipVariant(2).stroke(), Kind::HipVariant(0).stroke());
    }

    #[test]
    fn presses_differ_in_colour_and_shape() {
        assert_eq!(look_at(0).color, PALETTE[0]);
        assert_ne!(look_at(0).shape, look_at(1).shape);
        assert_ne!(look_at(3).color, look_at(4).color);
        assert_eq!(look_at(PALETTE.len()).color, PALETTE[0]);
        assert!(Segment::Trunk.width() > Segment::Legs.width());
        assert!(
            Segment::Trunk.marker(look_at(1)).filled && !Segment::Legs.marker(look_at(1)).filled
        );
    }
}
