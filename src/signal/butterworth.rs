//! Zero-lag Butterworth low-pass: a 2nd-order section run forward and backward (4th order
//! overall, no phase lag), with the cutoff corrected for the double pass (Winter 2009, §3.4:
//! f_adj = f_c / (√2 − 1)^{1/4}) so that the result is −3 dB at f_c. The ends are padded by odd
//! reflection so the filter starts and ends on the data's own trend.

/// Why a series cannot be filtered.
#[derive(Debug, Clone, PartialEq)]
pub struct FilterError(pub String);

/// A frequency for a message: at most 6 decimals, no trailing zeros.
fn hz(f: f64) -> String {
    let s = format!("{f:.6}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

/// Filters `x` sampled at `fs` Hz with cutoff `fc` Hz.
pub fn lowpass_zero_lag(x: &[f64], fs: f64, fc: f64) -> Result<Vec<f64>, FilterError> {
    if fs.is_nan() || fs <= 0.0 || !fs.is_finite() {
        return Err(FilterError(format!(
            "sampling rate {fs} Hz is not positive"
        )));
    }
    if fc.is_nan() || fc <= 0.0 || fc >= 0.5 * fs * 0.802 {
        return Err(FilterError(format!(
            "cutoff {fc} Hz must be positive and below {} Hz: 0.802 × the Nyquist frequency {} Hz of the {} Hz sampling (each pass filters at cutoff / 0.802, which must stay below Nyquist)",
            hz(0.5 * fs * 0.802),
            hz(0.5 * fs),
            hz(fs)
        )));
    }
    let n = x.len();
    if n < 4 {
        return Err(FilterError(format!("{n} samples are too few to filter")));
    }
    // Double-pass correction and bilinear transform with pre-warping.
    let f_adj = fc / (2f64.sqrt() - 1.0).powf(0.25);
    let wc = (std::f64::consts::PI * f_adj / fs).tan();
    let k1 = 2f64.sqrt() * wc;
    let k2 = wc * wc;
    let a0 = k2 / (1.0 + k1 + k2);
    let (a1, a2) = (2.0 * a0, a0);
    let k3 = 2.0 * a0 / k2;
    let b1 = -2.0 * a0 + k3;
    let b2 = 1.0 - 2.0 * a0 - k3;
    // odd reflection padding
    let pad = (3.0 * fs / fc).ceil() as usize;
    let pad = pad.min(n - 1);
    let mut y: Vec<f64> = Vec::with_capacity(n + 2 * pad);
    for i in (1..=pad).rev() {
        y.push(2.0 * x[0] - x[i]);
    }
    y.extend_from_slice(x);
    for i in 1..=pad {
        y.push(2.0 * x[n - 1] - x[n - 1 - i]);
    }
    let pass = |s: &mut Vec<f64>| {
        let (mut x1, mut x2, mut y1, mut y2) = (s[0], s[0], s[0], s[0]);
        for v in s.iter_mut() {
            let x0 = *v;
            let y0 = a0 * x0 + a1 * x1 + a2 * x2 + b1 * y1 + b2 * y2;
            x2 = x1;
            x1 = x0;
            y2 = y1;
            y1 = y0;
            *v = y0;
        }
    };
    pass(&mut y);
    y.reverse();
    pass(&mut y);
    y.reverse();
    Ok(y[pad..pad + n].to_vec())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn passes_slow_signals_and_attenuates_fast_ones() {
        let fs = 100.0;
        let t: Vec<f64> = (0..400).map(|i| i as f64 / fs).collect();
        let slow: Vec<f64> = t
            .iter()
            .map(|t| (2.0 * std::f64::consts::PI * 1.0 * t).sin())
            .collect();
        let fast: Vec<f64> = t
            .iter()
            .map(|t| (2.0 * std::f64::consts::PI * 30.0 * t).sin())
            .collect();
        let mixed: Vec<f64> = slow.iter().zip(&fast).map(|(a, b)| a + b).collect();
        let y = lowpass_zero_lag(&mixed, fs, 6.0).unwrap();
        // interior: the 1 Hz part passes with no lag, the 30 Hz part is gone
        for i in 50..350 {
            assert!(
                (y[i] - slow[i]).abs() < 0.01,
                "{i}: {} vs {}",
                y[i],
                slow[i]
            );
        }
    }

    #[test]
    fn is_minus_3_db_at_the_cutoff() {
        let fs = 200.0;
        let fc = 6.0;
        let t: Vec<f64> = (0..4000).map(|i| i as f64 / fs).collect();
        let x: Vec<f64> = t
            .iter()
            .map(|t| (2.0 * std::f64::consts::PI * fc * t).sin())
            .collect();
        let y = lowpass_zero_lag(&x, fs, fc).unwrap();
        let amp = y[1000..3000].iter().fold(0.0f64, |a, v| a.max(v.abs()));
        assert!((amp - 0.5f64.sqrt()).abs() < 0.01, "gain at cutoff {amp}");
    }

    #[test]
    fn refuses_a_cutoff_above_nyquist() {
        assert!(lowpass_zero_lag(&[0.0; 10], 60.0, 40.0).is_err());
    }

    #[test]
    fn the_bound_is_0_802_of_nyquist_and_the_error_says_so() {
        let x = [0.0; 10];
        assert!(lowpass_zero_lag(&x, 60.0, 24.05).is_ok());
        let e = lowpass_zero_lag(&x, 60.0, 24.07).unwrap_err().0;
        assert!(
            e.contains("below 24.06 Hz")
                && e.contains("Nyquist frequency 30 Hz")
                && e.contains("60 Hz sampling"),
            "{e}"
        );
        for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            assert!(lowpass_zero_lag(&x, 60.0, bad).is_err(), "{bad}");
        }
    }
}
