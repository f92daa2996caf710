//! Decimation for drawing: which samples a plot or a trajectory line draws, so that a long
//! run (10,000 s at 0.1 s: 100,001 samples) draws as fast as a short one and looks the same.
//! The page keeps every sample (the instruments and the cursor read them all); only the lines
//! are drawn through the chosen ones.
//!
//! The samples are split into `buckets` runs of equal length; each bucket keeps its first and
//! last sample and, per column, the samples of its smallest and largest value (min–max
//! decimation), so every peak and every step stays visible at the drawn resolution.

/// Indices of the samples to draw, ascending: all of them when there are at most
/// `4 · buckets`, else per bucket its first and last sample and each column's minimum and
/// maximum. A NaN is never a minimum or maximum.
pub fn indices(len: usize, columns: &[&[f64]], buckets: usize) -> Vec<u32> {
    let buckets = buckets.max(1);
    if len <= 4 * buckets {
        return (0..len as u32).collect();
    }
    let mut keep = Vec::with_capacity(buckets * (2 + 2 * columns.len()));
    for b in 0..buckets {
        let lo = b * len / buckets;
        let hi = ((b + 1) * len / buckets).max(lo + 1);
        keep.push(lo as u32);
        keep.push((hi - 1) as u32);
        for c in columns {
            let (mut imin, mut imax) = (None::<usize>, None::<usize>);
            for k in lo..hi.min(c.len()) {
                let v = c[k];
                if v.is_nan() {
                    continue;
                }
                if imin.is_none_or(|i| v < c[i]) {
                    imin = Some(k);
                }
                if imax.is_none_or(|i| v > c[i]) {
                    imax = Some(k);
                }
            }
            keep.extend(imin.map(|i| i as u32));
            keep.extend(imax.map(|i| i as u32));
        }
    }
    keep.sort_unstable();
    keep.dedup();
    keep
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn short_runs_keep_every_sample() {
        let c = [1.0, 2.0, 3.0];
        assert_eq!(indices(3, &[&c], 10), vec![0, 1, 2]);
    }

    #[test]
    fn peaks_survive() {
        // 100,000 samples of zeros with one spike up and one down.
        let mut c = vec![0.0; 100_000];
        c[12_345] = 5.0;
        c[67_890] = -3.0;
        let k = indices(c.len(), &[&c], 1000);
        assert!(k.len() <= 1000 * 4);
        assert!(k.contains(&12_345) && k.contains(&67_890));
        assert_eq!(*k.first().unwrap(), 0);
        assert_eq!(*k.last().unwrap(), 99_999);
        assert!(k.windows(2).all(|w| w[0] < w[1]));
    }
}
