//! The order statistics the model and its readers share, so that "the median" means one
//! thing wherever a length, a time step or a distance is summarized.

/// The median: the middle value of the sorted samples, the mean of the two middle values for
/// an even count; NaN when there are none.
pub fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    match n {
        0 => f64::NAN,
        _ if n % 2 == 1 => v[n / 2],
        _ => 0.5 * (v[n / 2 - 1] + v[n / 2]),
    }
}

/// The upper median: the sample at index n / 2 of the sorted samples, always one of them
/// (a time step that occurs, a distance that was measured); None when there are none.
pub fn upper_median(mut v: Vec<f64>) -> Option<f64> {
    v.sort_by(f64::total_cmp);
    v.get(v.len() / 2).copied()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn medians_of_odd_and_even_counts() {
        assert_eq!(median(vec![3.0, 1.0, 2.0]), 2.0);
        assert_eq!(median(vec![4.0, 1.0, 3.0, 2.0]), 2.5);
        assert!(median(vec![]).is_nan());
        assert_eq!(upper_median(vec![4.0, 1.0, 3.0, 2.0]), Some(3.0));
        assert_eq!(upper_median(vec![5.0, 1.0, 3.0]), Some(3.0));
        assert_eq!(upper_median(vec![]), None);
    }
}
