//! Following one person through the frames of a pose detector (OpenPose, MediaPipe Tasks),
//! which lists everyone it sees in each frame, in no stable order.
//!
//! The rule: the track starts from one person of the first frame with anyone (the largest,
//! or the one the user names by index) and in every later frame takes the person who is
//! consistent with it, judged by what a person keeps and a bystander rarely shares:
//!
//! - **position**: the median distance between the candidate's keypoints and the same
//!   keypoints of the last frame where the tracked person was seen is at most
//!   `L * (JITTER + MAX_SPEED * dt)`, with `dt` the time since that frame and `L` the
//!   track's chain length (below);
//! - **size**: the median, over the segments the model uses (wrist-shoulder, shoulder-hip,
//!   hip-ankle, right and left) that both show, of the candidate's segment length over the
//!   track's (the median of its last `WINDOW` sightings) lies within `1/SIZE_RATIO` and
//!   `SIZE_RATIO`;
//! - **identity**: the candidate does not continue another person's track. The others are
//!   tracked by the same two tests (bystander tracks, forgotten `BYSTANDER_MEMORY_S` after
//!   their last sighting), and a candidate that fits one of them better, as a fraction of
//!   the displacement each allows, is that person. So a coach seen beside the gymnast stays
//!   the coach however long she is missing.
//!
//! `L` is three times the track's median segment length: about arm + trunk + legs, the chain
//! the model is made of. Comparing keypoint by keypoint rather than centres makes posture
//! count as well: a coach standing upright beside an inverted gymnast has his wrists where
//! her ankles are. If several people are consistent the nearest is taken (and the frame is
//! counted as ambiguous); if none is, the tracked person is missing in that frame, and the
//! frame is a gap, never another person.

// The upper median (no averaging: the value is one of the samples).
use handstand::statistics::upper_median;

/// Which detected person to follow.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Person {
    /// The largest person (the greatest distance of a keypoint from that person's keypoint
    /// centroid) of the first frame with anyone, then tracked by continuity. The reader's
    /// rule from the start, kept: the camera is framed on the gymnast, who is then usually
    /// the largest; where a coach is larger, name the gymnast with `Index`.
    Track,
    /// The n-th person (from 0) listed in the first frame with anyone, then tracked by
    /// continuity.
    Index(usize),
}

/// Median keypoint displacement allowed between any two frames, in chain lengths: keypoint
/// jitter of the detectors (OpenPose and MediaPipe place a joint within a few per cent of
/// the body's size from frame to frame) with a wide margin.
pub const JITTER: f64 = 0.1;

/// Fastest median keypoint speed, in chain lengths per second. 3 chain lengths (about 5 m)
/// per second is faster than the body falling the ~1 m from handstand height (sqrt(2 g *
/// 1 m) = 4.4 m/s) and far faster than a press, whose centre of mass moves well under
/// 1 m/s; a bystander standing a chain length away is still out of reach after a gap of a
/// few frames (0.13 s at 30 frames/s allows 0.5 chain lengths).
pub const MAX_SPEED: f64 = 3.0;

/// Largest ratio between a candidate's segment lengths and the track's. A segment turned
/// 40 degrees out of the image plane looks cos 40 = 0.77 times as long, a ratio of 1.3;
/// the margin above is keypoint noise. A person whose segments differ by more is someone else, or seen at
/// another distance from the camera.
pub const SIZE_RATIO: f64 = 1.4;

/// How long another person's track is remembered after that person was last seen, s.
/// After 1 s the speed bound reaches 3 chain lengths, most of the picture: an older
/// sighting says nothing about where that person is.
pub const BYSTANDER_MEMORY_S: f64 = 1.0;

/// Sightings of each segment whose median is the track's segment length.
pub const WINDOW: usize = 5;

/// Fewest keypoints a candidate must share with the track to be compared by position.
pub const MIN_SHARED_KEYPOINTS: usize = 3;

/// One person's keypoints, image coordinates; None where the detector did not see them.
pub type Pose = Vec<Option<[f64; 2]>>;

/// The keypoint pairs (indices into a pose) whose distances are the segments the model
/// uses: wrist-shoulder, shoulder-hip, hip-ankle, right then left.
pub type Segments = [(usize, usize); 6];

/// One frame as the tracker sees it: its time and everyone detected in it, in the file's
/// order.
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    pub time_s: f64,
    pub people: Vec<Pose>,
}

/// Where the track started.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Start {
    pub frame: usize,
    pub person: Person,
}

/// What the tracker did.
#[derive(Clone, Debug, PartialEq)]
pub struct Track {
    /// Per frame, the index of the followed person in that frame's list; None: missing.
    pub chosen: Vec<Option<usize>>,
    /// The first frame with anyone; None when nobody is detected at all.
    pub start: Option<Start>,
    /// Frames where the followed person is missing although others were detected: each of
    /// them was inconsistent with the track or continued another person's track.
    pub rejected: Vec<usize>,
    /// Frames where more than one person was consistent with the track; the nearest was
    /// taken.
    pub ambiguous: Vec<usize>,
}

/// `Person::Index` names a person the first frame with anyone does not list.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct NoSuchPerson {
    pub frame: usize,
    pub index: usize,
    pub people: usize,
}

fn distance(a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}

/// The greatest distance of a keypoint from the pose's keypoint centroid.
fn spread(pose: &[Option<[f64; 2]>]) -> Option<f64> {
    let seen: Vec<[f64; 2]> = pose.iter().flatten().copied().collect();
    if seen.is_empty() {
        return None;
    }
    let n = seen.len() as f64;
    let c = [
        seen.iter().map(|p| p[0]).sum::<f64>() / n,
        seen.iter().map(|p| p[1]).sum::<f64>() / n,
    ];
    Some(seen.iter().map(|p| distance(*p, c)).fold(0.0, f64::max))
}

/// The index of the largest person (by `spread`); None when nobody shows a keypoint.
fn largest(people: &[Pose]) -> Option<usize> {
    people
        .iter()
        .enumerate()
        .filter_map(|(i, p)| spread(p).map(|s| (i, s)))
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(i, _)| i)
}

fn segment_lengths(pose: &[Option<[f64; 2]>], segments: &Segments) -> [Option<f64>; 6] {
    segments.map(|(a, b)| {
        match (
            pose.get(a).copied().flatten(),
            pose.get(b).copied().flatten(),
        ) {
            (Some(p), Some(q)) => Some(distance(p, q)).filter(|d| d.is_finite() && *d > 0.0),
            _ => None,
        }
    })
}

/// The median distance between the keypoints two poses both show, when they share enough.
fn displacement(a: &[Option<[f64; 2]>], b: &[Option<[f64; 2]>]) -> Option<f64> {
    let d: Vec<f64> = a
        .iter()
        .zip(b)
        .filter_map(|(p, q)| Some(distance((*p)?, (*q)?)))
        .collect();
    if d.len() < MIN_SHARED_KEYPOINTS {
        return None;
    }
    upper_median(d)
}

/// The tracked person as last seen.
struct State<'a> {
    pose: &'a [Option<[f64; 2]>],
    time_s: f64,
    /// Per segment, its last `WINDOW` lengths.
    lengths: [Vec<f64>; 6],
}

impl<'a> State<'a> {
    fn new(pose: &'a [Option<[f64; 2]>], time_s: f64, segments: &Segments) -> Self {
        let mut s = State {
            pose,
            time_s,
            lengths: Default::default(),
        };
        s.see(pose, time_s, segments);
        s
    }

    fn see(&mut self, pose: &'a [Option<[f64; 2]>], time_s: f64, segments: &Segments) {
        self.pose = pose;
        self.time_s = time_s;
        for (window, length) in self.lengths.iter_mut().zip(segment_lengths(pose, segments)) {
            if let Some(l) = length {
                if window.len() == WINDOW {
                    window.remove(0);
                }
                window.push(l);
            }
        }
    }

    /// How far the candidate is from this track, as a fraction of the displacement
    /// allowed: Some (at most 1) if it is consistent in size and position (module doc).
    fn cost(
        &self,
        candidate: &[Option<[f64; 2]>],
        time_s: f64,
        segments: &Segments,
    ) -> Option<f64> {
        let reference: Vec<Option<f64>> = self
            .lengths
            .iter()
            .map(|w| upper_median(w.clone()))
            .collect();
        let ratios = reference
            .iter()
            .zip(segment_lengths(candidate, segments))
            .filter_map(|(r, c)| Some(c? / (*r)?))
            .collect();
        let size = upper_median(ratios)?;
        if !(1.0 / SIZE_RATIO..=SIZE_RATIO).contains(&size) {
            return None;
        }
        let chain = 3.0 * upper_median(reference.into_iter().flatten().collect())?;
        let allowed = chain * (JITTER + MAX_SPEED * (time_s - self.time_s).max(0.0));
        let cost = displacement(self.pose, candidate)? / allowed;
        (cost <= 1.0).then_some(cost)
    }
}

/// Moves the other people's tracks on to this frame: each person not followed continues
/// the bystander track it is most consistent with (one person per track) or starts one;
/// tracks unseen for longer than `BYSTANDER_MEMORY_S` are dropped.
fn follow_bystanders<'a>(
    bystanders: &mut Vec<State<'a>>,
    people: &'a [Pose],
    followed: Option<usize>,
    time_s: f64,
    segments: &Segments,
) {
    let mut taken = vec![false; bystanders.len()];
    for (i, p) in people.iter().enumerate() {
        if Some(i) == followed || !p.iter().any(Option::is_some) {
            continue;
        }
        let best = bystanders
            .iter()
            .enumerate()
            .filter(|(j, _)| !taken[*j])
            .filter_map(|(j, b)| Some((j, b.cost(p, time_s, segments)?)))
            .min_by(|a, b| a.1.total_cmp(&b.1));
        match best {
            Some((j, _)) => {
                taken[j] = true;
                bystanders[j].see(p, time_s, segments);
            }
            None => {
                bystanders.push(State::new(p, time_s, segments));
                taken.push(true);
            }
        }
    }
    bystanders.retain(|b| time_s - b.time_s <= BYSTANDER_MEMORY_S);
}

/// Follows one person through `frames` (module doc for the rule).
pub fn track(frames: &[Frame], segments: &Segments, person: Person) -> Result<Track, NoSuchPerson> {
    let mut out = Track {
        chosen: vec![None; frames.len()],
        start: None,
        rejected: Vec::new(),
        ambiguous: Vec::new(),
    };
    let Some((first, biggest)) = frames
        .iter()
        .enumerate()
        .find_map(|(k, f)| Some((k, largest(&f.people)?)))
    else {
        return Ok(out);
    };
    let people = &frames[first].people;
    let chosen = match person {
        Person::Track => biggest,
        Person::Index(i) if i < people.len() => i,
        Person::Index(index) => {
            return Err(NoSuchPerson {
                frame: first,
                index,
                people: people.len(),
            })
        }
    };
    out.start = Some(Start {
        frame: first,
        person,
    });
    out.chosen[first] = Some(chosen);
    let mut state = State::new(&people[chosen], frames[first].time_s, segments);
    let mut bystanders = Vec::new();
    follow_bystanders(
        &mut bystanders,
        people,
        Some(chosen),
        frames[first].time_s,
        segments,
    );
    for (k, frame) in frames.iter().enumerate().skip(first + 1) {
        let t = frame.time_s;
        let fits: Vec<(usize, f64)> = frame
            .people
            .iter()
            .enumerate()
            .filter_map(|(i, p)| {
                let own = state.cost(p, t, segments)?;
                let other = bystanders
                    .iter()
                    .filter_map(|b| b.cost(p, t, segments))
                    .fold(f64::INFINITY, f64::min);
                (own < other).then_some((i, own))
            })
            .collect();
        let pick = fits.iter().min_by(|a, b| a.1.total_cmp(&b.1)).map(|f| f.0);
        match pick {
            Some(i) => {
                if fits.len() > 1 {
                    out.ambiguous.push(k);
                }
                out.chosen[k] = Some(i);
                state.see(&frame.people[i], t, segments);
            }
            None if frame.people.iter().any(|p| p.iter().any(Option::is_some)) => {
                out.rejected.push(k)
            }
            None => {}
        }
        follow_bystanders(&mut bystanders, &frame.people, pick, t, segments);
    }
    Ok(out)
}

/// Frame numbers as ranges, `3-5, 9`, the first ten of them.
pub fn ranges(frames: &[usize]) -> String {
    let mut runs: Vec<(usize, usize)> = Vec::new();
    for &f in frames {
        match runs.last_mut() {
            Some(r) if r.1 + 1 == f => r.1 = f,
            _ => runs.push((f, f)),
        }
    }
    let shown: Vec<String> = runs
        .iter()
        .take(10)
        .map(|&(a, b)| {
            if a == b {
                a.to_string()
            } else {
                format!("{a}-{b}")
            }
        })
        .collect();
    let more = if runs.len() > 10 { ", ..." } else { "" };
    format!("{}{more}", shown.join(", "))
}

impl Track {
    /// Frames where the followed person is missing (before the start as well).
    pub fn missing(&self) -> Vec<usize> {
        (0..self.chosen.len())
            .filter(|&k| self.chosen[k].is_none())
            .collect()
    }

    /// What the tracker did, for the marker set's notes.
    pub fn notes(&self, frames: &[Frame]) -> Vec<String> {
        let mut notes = Vec::new();
        let crowded = frames.iter().filter(|f| f.people.len() > 1).count();
        if let (Some(start), true) = (self.start, crowded > 0) {
            notes.push(format!(
                "{crowded} frame(s) show more than one person; followed {} of frame {}, then tracked by position and segment lengths",
                match start.person {
                    Person::Track => "the largest person".to_string(),
                    Person::Index(i) => format!("person {i}"),
                },
                start.frame
            ));
        }
        let missing = self.missing();
        if !missing.is_empty() {
            notes.push(format!(
                "the followed person is missing in {} of {} frames ({}): gaps, filled up to the longest gap allowed, or refused",
                missing.len(),
                frames.len(),
                ranges(&missing)
            ));
        }
        if !self.rejected.is_empty() {
            notes.push(format!(
                "in {} of them ({}) other people were detected and rejected: not where the followed person could be, not of its size, or continuing another person's track",
                self.rejected.len(),
                ranges(&self.rejected)
            ));
        }
        if !self.ambiguous.is_empty() {
            notes.push(format!(
                "in {} frame(s) ({}) more than one person was consistent with the track; the nearest was taken",
                self.ambiguous.len(),
                ranges(&self.ambiguous)
            ));
        }
        notes
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A chain of wrist, shoulder, hip, ankle; each segment listed twice as both "sides".
    const CHAIN: Segments = [(0, 1), (1, 2), (2, 3), (0, 1), (1, 2), (2, 3)];

    /// Arms and trunk 100, legs 150 (chain length 3 x 100 = 300), wrist at (x, 0).
    fn pose(x: f64, scale: f64) -> Pose {
        [0.0, 100.0, 200.0, 350.0]
            .iter()
            .map(|y| Some([x, y * scale]))
            .collect()
    }

    fn frames(t: &[f64], people: Vec<Vec<Pose>>) -> Vec<Frame> {
        t.iter()
            .zip(people)
            .map(|(&time_s, people)| Frame { time_s, people })
            .collect()
    }

    #[test]
    fn position_bound_is_jitter_plus_speed_times_elapsed_time() {
        // 0.1 s after the last sighting: 300 * (0.1 + 3 * 0.1) = 120 allowed.
        for (dx, kept) in [(119.0, true), (121.0, false)] {
            let f = frames(&[0.0, 0.1], vec![vec![pose(0.0, 1.0)], vec![pose(dx, 1.0)]]);
            let t = track(&f, &CHAIN, Person::Track).unwrap();
            assert_eq!(t.chosen, vec![Some(0), kept.then_some(0)], "dx {dx}");
            assert_eq!(t.rejected, if kept { vec![] } else { vec![1] });
        }
        // The same step 0.2 s later (a frame in between missing) is within reach: 210.
        let f = frames(
            &[0.0, 0.1, 0.2],
            vec![vec![pose(0.0, 1.0)], vec![], vec![pose(200.0, 1.0)]],
        );
        let t = track(&f, &CHAIN, Person::Track).unwrap();
        assert_eq!(t.chosen, vec![Some(0), None, Some(0)]);
        assert_eq!((t.missing(), t.rejected.clone()), (vec![1], vec![]));
    }

    #[test]
    fn a_person_continuing_another_track_is_not_taken() {
        // 200 away 0.2 s later is within reach (previous test), but not when that person
        // was seen there all along as someone else.
        let f = frames(
            &[0.0, 0.1, 0.2],
            vec![
                vec![pose(0.0, 1.0), pose(200.0, 1.0)],
                vec![pose(200.0, 1.0)],
                vec![pose(200.0, 1.0)],
            ],
        );
        let t = track(&f, &CHAIN, Person::Index(0)).unwrap();
        assert_eq!(
            (t.chosen, t.rejected),
            (vec![Some(0), None, None], vec![1, 2])
        );
        // A bystander unseen for over BYSTANDER_MEMORY_S no longer claims anyone.
        let f = frames(
            &[0.0, 1.05, 1.1],
            vec![
                vec![pose(0.0, 1.0), pose(3000.0, 1.0)],
                vec![pose(0.0, 1.0)],
                vec![pose(3000.0, 1.0)],
            ],
        );
        let t = track(&f, &CHAIN, Person::Index(0)).unwrap();
        assert_eq!(t.chosen, vec![Some(0), Some(0), None]);
    }

    #[test]
    fn size_bound_is_a_ratio_of_segment_lengths() {
        // Scaled about the wrist: 1.39 is kept, 1.41 is someone else though just as near
        // (median displacement 82 of 120 allowed).
        for (scale, kept) in [(1.39, true), (1.41, false), (1.0 / 1.41, false)] {
            let f = frames(
                &[0.0, 0.1],
                vec![vec![pose(0.0, 1.0)], vec![pose(0.0, scale)]],
            );
            let t = track(&f, &CHAIN, Person::Track).unwrap();
            assert_eq!(t.chosen[1], kept.then_some(0), "scale {scale}");
        }
    }

    #[test]
    fn start_and_ambiguity() {
        let f = frames(
            &[0.0, 0.1, 0.2],
            vec![
                vec![],
                vec![pose(0.0, 1.0), pose(1000.0, 1.2)],
                vec![pose(1000.0, 1.2), pose(1010.0, 1.2), pose(5.0, 1.0)],
            ],
        );
        let t = track(&f, &CHAIN, Person::Track).unwrap();
        assert_eq!(t.start.unwrap().frame, 1);
        assert_eq!(t.chosen, vec![None, Some(1), Some(0)]);
        assert_eq!(
            t.ambiguous,
            vec![2],
            "both at 1000 and 1010 fit; the nearest is kept"
        );
        let t = track(&f, &CHAIN, Person::Index(0)).unwrap();
        assert_eq!(
            (t.chosen, t.ambiguous),
            (vec![None, Some(0), Some(2)], vec![])
        );
        assert_eq!(
            track(&f, &CHAIN, Person::Index(2)),
            Err(NoSuchPerson {
                frame: 1,
                index: 2,
                people: 2
            })
        );
        let nobody = frames(&[0.0], vec![vec![vec![None; 4]]]);
        let t = track(&nobody, &CHAIN, Person::Track).unwrap();
        assert_eq!((t.chosen, t.start), (vec![None], None));
    }

    #[test]
    fn ranges_are_runs() {
        assert_eq!(ranges(&[1, 2, 3, 7, 9, 10]), "1-3, 7, 9-10");
        let many: Vec<usize> = (0..30).step_by(2).collect();
        assert_eq!(ranges(&many), "0, 2, 4, 6, 8, 10, 12, 14, 16, 18, ...");
    }
}
