//! The numbers Prassas (1988) prints about his five presses, typed from the paper so that a
//! study can stand this run's numbers beside them.
//!
//! Table 2, "Temporal Results" (in the Results section, between pp. 329 and 338 of
//! International Journal of Sport Biomechanics 4, 326-341): per subject the film's total time and its shares before and after GHJF, with the
//! simulation's in parentheses. Typed from the extracted text of the paper
//! (`shared/seed/000_39c71bf08edf434d.txt`, the line "Tot. time (lT) 6 (5.9) 5.5 (5.6) ...")
//! and checked against it twice.
//!
//! Table 1 ("Selected Parameters of the Straight Arms/Flexed Hip Press": wrist, shoulder and
//! hip joint angles and CM position at IP, GHJF and FP) is not here: the text extraction of
//! the paper kept its row and column labels but lost every value (docs/MODEL.md, first
//! paragraph), so there is no number of it to type.

/// One press's timing as Table 2 prints it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PaperTiming {
    /// Tot. time (TT), s.
    pub total_time_s: f64,
    /// % of TT from IP to GHJF.
    pub pct_ip_to_ghjf: f64,
    /// % of TT from GHJF to FP.
    pub pct_ghjf_to_fp: f64,
}

impl PaperTiming {
    /// The share of the total time before GHJF, as a fraction.
    pub fn share_before_ghjf(&self) -> f64 {
        self.pct_ip_to_ghjf / 100.0
    }
}

/// One subject's column of Table 2: the film (experimental) and the simulation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PaperTable2 {
    pub film: PaperTiming,
    pub simulation: PaperTiming,
}

const fn timing(total_time_s: f64, pct_ip_to_ghjf: f64, pct_ghjf_to_fp: f64) -> PaperTiming {
    PaperTiming {
        total_time_s,
        pct_ip_to_ghjf,
        pct_ghjf_to_fp,
    }
}

/// Table 2 of the paper, subjects 1 to 5 in order. Subject 5's film did not reach the
/// handstand (its "FP" is where the press stopped); his simulation was completed to the
/// handstand, hence its longer time.
pub const TABLE2: [PaperTable2; 5] = [
    PaperTable2 {
        film: timing(6.0, 37.0, 63.0),
        simulation: timing(5.9, 37.0, 63.0),
    },
    PaperTable2 {
        film: timing(5.5, 33.0, 67.0),
        simulation: timing(5.6, 34.0, 66.0),
    },
    PaperTable2 {
        film: timing(6.0, 35.0, 65.0),
        simulation: timing(5.9, 37.0, 63.0),
    },
    PaperTable2 {
        film: timing(5.3, 28.0, 72.0),
        simulation: timing(5.4, 33.0, 67.0),
    },
    PaperTable2 {
        film: timing(3.7, 43.0, 57.0),
        simulation: timing(5.4, 35.0, 65.0),
    },
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table2_shares_add_up_to_the_whole_press() {
        // Every column of Table 2 splits its total at GHJF: the two shares sum to 100 %.
        for (i, t) in TABLE2.iter().enumerate() {
            for x in [t.film, t.simulation] {
                assert_eq!(
                    x.pct_ip_to_ghjf + x.pct_ghjf_to_fp,
                    100.0,
                    "subject {}",
                    i + 1
                );
            }
        }
    }

    #[test]
    fn table2_reads_as_the_paper_prints_it() {
        // The line of the paper, "Tot. time (TT) 6 (5.9) 5.5 (5.6) 6 (5.9) 5.3 (5.4) 3.7 (5.4)",
        // and the shares "37 (37) 33 (34) 35 (37) 28 (33) 43 (35)".
        let total: Vec<(f64, f64)> = TABLE2
            .iter()
            .map(|t| (t.film.total_time_s, t.simulation.total_time_s))
            .collect();
        assert_eq!(
            total,
            [(6.0, 5.9), (5.5, 5.6), (6.0, 5.9), (5.3, 5.4), (3.7, 5.4)]
        );
        let before: Vec<(f64, f64)> = TABLE2
            .iter()
            .map(|t| (t.film.pct_ip_to_ghjf, t.simulation.pct_ip_to_ghjf))
            .collect();
        assert_eq!(
            before,
            [
                (37.0, 37.0),
                (33.0, 34.0),
                (35.0, 37.0),
                (28.0, 33.0),
                (43.0, 35.0)
            ]
        );
        assert_eq!(TABLE2[4].simulation.share_before_ghjf(), 0.35);
    }
}
