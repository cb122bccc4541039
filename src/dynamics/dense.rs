//! The two kernels of the small dense products in the per-frame algebra (n ≲ 50), written so
//! that the compiler vectorizes them: a dot product with independent partial sums (a single
//! running sum is one long chain of dependent additions, bound by their latency), and an axpy.

/// Σ aᵢbᵢ over the common length, as four interleaved partial sums added at the end.
#[inline]
pub fn dot(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len().min(b.len());
    let (a, b) = (&a[..n], &b[..n]);
    let mut s = [0.0f64; 4];
    let mut ca = a.chunks_exact(4);
    let mut cb = b.chunks_exact(4);
    for (x, y) in (&mut ca).zip(&mut cb) {
        for l in 0..4 {
            s[l] += x[l] * y[l];
        }
    }
    let tail: f64 = ca
        .remainder()
        .iter()
        .zip(cb.remainder())
        .map(|(x, y)| x * y)
        .sum();
    (s[0] + s[1]) + (s[2] + s[3]) + tail
}

/// y += a·x over the common length.
#[inline]
pub fn axpy(y: &mut [f64], x: &[f64], a: f64) {
    for (y, x) in y.iter_mut().zip(x) {
        *y += a * x;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dot_and_axpy_agree_with_plain_loops() {
        for n in 0..12usize {
            let a: Vec<f64> = (0..n).map(|i| (i as f64 * 0.37).sin()).collect();
            let b: Vec<f64> = (0..n).map(|i| (i as f64 * 1.1).cos()).collect();
            let plain: f64 = a.iter().zip(&b).map(|(x, y)| x * y).sum();
            assert!((dot(&a, &b) - plain).abs() < 1e-14, "n = {n}");
            let mut y = b.clone();
            axpy(&mut y, &a, 2.5);
            for i in 0..n {
                assert_eq!(y[i], b[i] + 2.5 * a[i]);
            }
        }
    }
}
