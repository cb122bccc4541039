//! MINPACK's `lmdif` as OpenSim ships it (`OpenSim/Common/Lmdif.cpp`, a C translation with
//! OpenSim's changes: a fixed forward-difference step of 1e-5 in `fdjac2`, the initial step
//! bound reset to `factor` when |factor·‖D x‖| ≤ 1e-4, MACHEP = 1.2e-16, DWARF = 1e-38), used
//! by the torus to find the ring point nearest a line. Ported line by line for the problem sizes
//! the torus uses (m residuals ≥ n unknowns; the torus has m = n = 1). Matrices are stored by
//! columns, `fjac[i + m*j]`, as in the C code.

// A line-by-line port of C code: index counters are kept as the C code has them.
#![allow(clippy::explicit_counter_loop, clippy::needless_range_loop)]

const MACHEP: f64 = 1.2e-16;
const DWARF: f64 = 1.0e-38;

/// What `lmdif` reports (MINPACK's `info`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct LmdifResult {
    pub info: i32,
    pub nfev: i32,
}

/// The tolerances and limits OpenSim passes (see `WrapTorus::findClosestPoint`).
#[derive(Debug, Clone, Copy)]
pub(crate) struct LmdifOptions {
    pub ftol: f64,
    pub xtol: f64,
    pub gtol: f64,
    pub maxfev: i32,
    /// MINPACK's `mode` (1: scale by the Jacobian's column norms).
    pub mode: i32,
    /// The initial step bound factor.
    pub factor: f64,
}

/// Minimizes Σ fvec² over `x` (starting from `x`), `fcn(x, fvec)` computing the residuals.
pub(crate) fn lmdif<F>(mut fcn: F, m: usize, x: &mut [f64], opts: &LmdifOptions) -> LmdifResult
where
    F: FnMut(&[f64], &mut [f64]),
{
    let n = x.len();
    let (p1, p5, p25, p75, p0001) = (0.1, 0.5, 0.25, 0.75, 1.0e-4);
    let mut fvec = vec![0.0; m];
    let mut fjac = vec![0.0; m * n];
    let mut diag = vec![0.0; n];
    let mut qtf = vec![0.0; n];
    let mut wa1 = vec![0.0; n];
    let mut wa2 = vec![0.0; n];
    let mut wa3 = vec![0.0; n];
    let mut wa4 = vec![0.0; m];
    let mut ipvt = vec![0usize; n];
    let mut info = 0;

    if n == 0
        || m < n
        || opts.ftol < 0.0
        || opts.xtol < 0.0
        || opts.gtol < 0.0
        || opts.maxfev <= 0
        || opts.factor <= 0.0
    {
        return LmdifResult { info, nfev: 0 };
    }

    fcn(x, &mut fvec);
    let mut nfev = 1;
    let mut fnorm = enorm(&fvec);
    let mut par = 0.0;
    let mut iter = 1;
    let mut xnorm = 0.0;
    let mut delta = 0.0;

    'outer: loop {
        fdjac2(&mut fcn, m, x, &fvec, &mut fjac, &mut wa4);
        qrfac(m, n, &mut fjac, &mut ipvt, &mut wa1, &mut wa2, &mut wa3);

        if iter == 1 {
            if opts.mode != 2 {
                for j in 0..n {
                    diag[j] = wa2[j];
                    if wa2[j] == 0.0 {
                        diag[j] = 1.0;
                    }
                }
            }
            for j in 0..n {
                wa3[j] = diag[j] * x[j];
            }
            xnorm = enorm(&wa3);
            delta = opts.factor * xnorm;
            if delta.abs() <= 1e-4 {
                delta = opts.factor;
            }
        }

        wa4.copy_from_slice(&fvec);
        let mut jj = 0;
        for j in 0..n {
            let temp3 = fjac[jj];
            if temp3 != 0.0 {
                let mut sum = 0.0;
                let mut ij = jj;
                for i in j..m {
                    sum += fjac[ij] * wa4[i];
                    ij += 1;
                }
                let temp = -sum / temp3;
                ij = jj;
                for i in j..m {
                    wa4[i] += fjac[ij] * temp;
                    ij += 1;
                }
            }
            fjac[jj] = wa1[j];
            jj += m + 1;
            qtf[j] = wa4[j];
        }

        let mut gnorm: f64 = 0.0;
        if fnorm != 0.0 {
            let mut jj = 0;
            for j in 0..n {
                let l = ipvt[j];
                if wa2[l] != 0.0 {
                    let mut sum = 0.0;
                    let mut ij = jj;
                    for q in qtf.iter().take(j + 1) {
                        sum += fjac[ij] * (q / fnorm);
                        ij += 1;
                    }
                    gnorm = dmax1(gnorm, (sum / wa2[l]).abs());
                }
                jj += m;
            }
        }
        if gnorm <= opts.gtol {
            info = 4;
        }
        if info != 0 {
            break 'outer;
        }
        if opts.mode != 2 {
            for j in 0..n {
                diag[j] = dmax1(diag[j], wa2[j]);
            }
        }

        loop {
            lmpar(
                n, &mut fjac, m, &ipvt, &diag, &qtf, delta, &mut par, &mut wa1, &mut wa2, &mut wa3,
                &mut wa4,
            );
            for j in 0..n {
                wa1[j] = -wa1[j];
                wa2[j] = x[j] + wa1[j];
                wa3[j] = diag[j] * wa1[j];
            }
            let pnorm = enorm(&wa3);
            if iter == 1 {
                delta = dmin1(delta, pnorm);
            }
            fcn(&wa2, &mut wa4);
            nfev += 1;
            let fnorm1 = enorm(&wa4);

            let mut actred = -1.0;
            if p1 * fnorm1 < fnorm {
                let temp = fnorm1 / fnorm;
                actred = 1.0 - temp * temp;
            }
            let mut jj = 0;
            for j in 0..n {
                wa3[j] = 0.0;
                let l = ipvt[j];
                let temp = wa1[l];
                let mut ij = jj;
                for i in 0..=j {
                    wa3[i] += fjac[ij] * temp;
                    ij += 1;
                }
                jj += m;
            }
            let temp1 = enorm(&wa3) / fnorm;
            let temp2 = (par.sqrt() * pnorm) / fnorm;
            let prered = temp1 * temp1 + (temp2 * temp2) / p5;
            let dirder = -(temp1 * temp1 + temp2 * temp2);
            let mut ratio = 0.0;
            if prered != 0.0 {
                ratio = actred / prered;
            }
            if ratio <= p25 {
                let mut temp = if actred >= 0.0 {
                    p5
                } else {
                    p5 * dirder / (dirder + p5 * actred)
                };
                if p1 * fnorm1 >= fnorm || temp < p1 {
                    temp = p1;
                }
                delta = temp * dmin1(delta, pnorm / p1);
                par /= temp;
            } else if par == 0.0 || ratio >= p75 {
                delta = pnorm / p5;
                par *= p5;
            }
            if ratio >= p0001 {
                for j in 0..n {
                    x[j] = wa2[j];
                    wa2[j] = diag[j] * x[j];
                }
                fvec.copy_from_slice(&wa4);
                xnorm = enorm(&wa2);
                fnorm = fnorm1;
                iter += 1;
            }
            if actred.abs() <= opts.ftol && prered <= opts.ftol && p5 * ratio <= 1.0 {
                info = 1;
            }
            if delta <= opts.xtol * xnorm {
                info = 2;
            }
            if actred.abs() <= opts.ftol && prered <= opts.ftol && p5 * ratio <= 1.0 && info == 2 {
                info = 3;
            }
            if info != 0 {
                break 'outer;
            }
            if nfev >= opts.maxfev {
                info = 5;
            }
            if actred.abs() <= MACHEP && prered <= MACHEP && p5 * ratio <= 1.0 {
                info = 6;
            }
            if delta <= MACHEP * xnorm {
                info = 7;
            }
            if gnorm <= MACHEP {
                info = 8;
            }
            if info != 0 {
                break 'outer;
            }
            if ratio >= p0001 {
                break;
            }
        }
    }
    LmdifResult { info, nfev }
}

fn dmax1(a: f64, b: f64) -> f64 {
    if a >= b {
        a
    } else {
        b
    }
}

fn dmin1(a: f64, b: f64) -> f64 {
    if a <= b {
        a
    } else {
        b
    }
}

/// `fdjac2` with OpenSim's fixed step h = 1e-5.
fn fdjac2<F>(fcn: &mut F, m: usize, x: &mut [f64], fvec: &[f64], fjac: &mut [f64], wa: &mut [f64])
where
    F: FnMut(&[f64], &mut [f64]),
{
    let h = 1e-5;
    let mut ij = 0;
    for j in 0..x.len() {
        let temp = x[j];
        x[j] = temp + h;
        fcn(x, wa);
        x[j] = temp;
        for i in 0..m {
            fjac[ij] = (wa[i] - fvec[i]) / h;
            ij += 1;
        }
    }
}

/// MINPACK's `enorm` (scaled Euclidean norm).
fn enorm(x: &[f64]) -> f64 {
    let rdwarf = 3.834e-20;
    let rgiant = 1.304e19;
    let (mut s1, mut s2, mut s3) = (0.0, 0.0, 0.0);
    let (mut x1max, mut x3max): (f64, f64) = (0.0, 0.0);
    let agiant = rgiant / x.len() as f64;
    for &xi in x {
        let xabs = xi.abs();
        if xabs > rdwarf && xabs < agiant {
            s2 += xabs * xabs;
            continue;
        }
        if xabs > rdwarf {
            if xabs > x1max {
                let temp = x1max / xabs;
                s1 = 1.0 + s1 * temp * temp;
                x1max = xabs;
            } else {
                let temp = xabs / x1max;
                s1 += temp * temp;
            }
            continue;
        }
        if xabs > x3max {
            let temp = x3max / xabs;
            s3 = 1.0 + s3 * temp * temp;
            x3max = xabs;
        } else if xabs != 0.0 {
            let temp = xabs / x3max;
            s3 += temp * temp;
        }
    }
    if s1 != 0.0 {
        let temp = s1 + (s2 / x1max) / x1max;
        return x1max * temp.sqrt();
    }
    if s2 != 0.0 {
        let temp = if s2 >= x3max {
            s2 * (1.0 + (x3max / s2) * (x3max * s3))
        } else {
            x3max * ((s2 / x3max) + (x3max * s3))
        };
        temp.sqrt()
    } else {
        x3max * s3.sqrt()
    }
}

/// `qrfac` with column pivoting (`pivot` = 1, as lmdif calls it).
fn qrfac(
    m: usize,
    n: usize,
    a: &mut [f64],
    ipvt: &mut [usize],
    rdiag: &mut [f64],
    acnorm: &mut [f64],
    wa: &mut [f64],
) {
    for j in 0..n {
        acnorm[j] = enorm(&a[m * j..m * j + m]);
        rdiag[j] = acnorm[j];
        wa[j] = rdiag[j];
        ipvt[j] = j;
    }
    let minmn = m.min(n);
    for j in 0..minmn {
        let mut kmax = j;
        for k in j..n {
            if rdiag[k] > rdiag[kmax] {
                kmax = k;
            }
        }
        if kmax != j {
            for i in 0..m {
                a.swap(i + m * j, i + m * kmax);
            }
            rdiag[kmax] = rdiag[j];
            wa[kmax] = wa[j];
            ipvt.swap(j, kmax);
        }
        let jj = j + m * j;
        let mut ajnorm = enorm(&a[jj..m * j + m]);
        if ajnorm != 0.0 {
            if a[jj] < 0.0 {
                ajnorm = -ajnorm;
            }
            for i in j..m {
                a[i + m * j] /= ajnorm;
            }
            a[jj] += 1.0;
            for k in j + 1..n {
                let mut sum = 0.0;
                for i in j..m {
                    sum += a[i + m * j] * a[i + m * k];
                }
                let temp = sum / a[j + m * j];
                for i in j..m {
                    a[i + m * k] -= temp * a[i + m * j];
                }
                if rdiag[k] != 0.0 {
                    let temp = a[j + m * k] / rdiag[k];
                    let temp = dmax1(0.0, 1.0 - temp * temp);
                    rdiag[k] *= temp.sqrt();
                    let temp = rdiag[k] / wa[k];
                    if 0.05 * temp * temp <= MACHEP {
                        rdiag[k] = enorm(&a[j + 1 + m * k..m * k + m]);
                        wa[k] = rdiag[k];
                    }
                }
            }
        }
        rdiag[j] = -ajnorm;
    }
}

/// `lmpar`: the Levenberg–Marquardt parameter for the step bound `delta`.
#[allow(clippy::too_many_arguments)]
fn lmpar(
    n: usize,
    r: &mut [f64],
    ldr: usize,
    ipvt: &[usize],
    diag: &[f64],
    qtb: &[f64],
    delta: f64,
    par: &mut f64,
    x: &mut [f64],
    sdiag: &mut [f64],
    wa1: &mut [f64],
    wa2: &mut [f64],
) {
    let (p1, p001) = (0.1, 0.001);
    let mut nsing = n;
    let mut jj = 0;
    for j in 0..n {
        wa1[j] = qtb[j];
        if r[jj] == 0.0 && nsing == n {
            nsing = j;
        }
        if nsing < n {
            wa1[j] = 0.0;
        }
        jj += ldr + 1;
    }
    for k in 0..nsing {
        let j = nsing - k - 1;
        wa1[j] /= r[j + ldr * j];
        let temp = wa1[j];
        for i in 0..j {
            wa1[i] -= r[i + ldr * j] * temp;
        }
    }
    for j in 0..n {
        x[ipvt[j]] = wa1[j];
    }

    let mut iter = 0;
    for j in 0..n {
        wa2[j] = diag[j] * x[j];
    }
    let mut dxnorm = enorm(&wa2[..n]);
    let mut fp = dxnorm - delta;
    if fp > p1 * delta {
        let mut parl = 0.0;
        if nsing >= n {
            for j in 0..n {
                let l = ipvt[j];
                wa1[j] = diag[l] * (wa2[l] / dxnorm);
            }
            for j in 0..n {
                let mut sum = 0.0;
                for i in 0..j {
                    sum += r[i + ldr * j] * wa1[i];
                }
                wa1[j] = (wa1[j] - sum) / r[j + ldr * j];
            }
            let temp = enorm(&wa1[..n]);
            parl = ((fp / delta) / temp) / temp;
        }
        for j in 0..n {
            let mut sum = 0.0;
            for i in 0..=j {
                sum += r[i + ldr * j] * qtb[i];
            }
            wa1[j] = sum / diag[ipvt[j]];
        }
        let gnorm = enorm(&wa1[..n]);
        let mut paru = gnorm / delta;
        if paru == 0.0 {
            paru = DWARF / dmin1(delta, p1);
        }
        *par = dmax1(*par, parl);
        *par = dmin1(*par, paru);
        if *par == 0.0 {
            *par = gnorm / dxnorm;
        }
        loop {
            iter += 1;
            if *par == 0.0 {
                *par = dmax1(DWARF, p001 * paru);
            }
            let temp = par.sqrt();
            for j in 0..n {
                wa1[j] = temp * diag[j];
            }
            qrsolv(n, r, ldr, ipvt, wa1, qtb, x, sdiag, wa2);
            for j in 0..n {
                wa2[j] = diag[j] * x[j];
            }
            dxnorm = enorm(&wa2[..n]);
            let temp = fp;
            fp = dxnorm - delta;
            if fp.abs() <= p1 * delta || (parl == 0.0 && fp <= temp && temp < 0.0) || iter == 10 {
                break;
            }
            for j in 0..n {
                let l = ipvt[j];
                wa1[j] = diag[l] * (wa2[l] / dxnorm);
            }
            for j in 0..n {
                wa1[j] /= sdiag[j];
                let temp = wa1[j];
                for i in j + 1..n {
                    wa1[i] -= r[i + ldr * j] * temp;
                }
            }
            let temp = enorm(&wa1[..n]);
            let parc = ((fp / delta) / temp) / temp;
            if fp > 0.0 {
                parl = dmax1(parl, *par);
            }
            if fp < 0.0 {
                paru = dmin1(paru, *par);
            }
            *par = dmax1(parl, *par + parc);
        }
    }
    if iter == 0 {
        *par = 0.0;
    }
}

/// `qrsolv`: solves the least-squares system with the diagonal D appended.
#[allow(clippy::too_many_arguments)]
fn qrsolv(
    n: usize,
    r: &mut [f64],
    ldr: usize,
    ipvt: &[usize],
    diag: &[f64],
    qtb: &[f64],
    x: &mut [f64],
    sdiag: &mut [f64],
    wa: &mut [f64],
) {
    for j in 0..n {
        for i in j..n {
            r[i + ldr * j] = r[j + ldr * i];
        }
        x[j] = r[j + ldr * j];
        wa[j] = qtb[j];
    }
    for j in 0..n {
        let l = ipvt[j];
        if diag[l] != 0.0 {
            for s in sdiag.iter_mut().take(n).skip(j) {
                *s = 0.0;
            }
            sdiag[j] = diag[l];
            let mut qtbpj = 0.0;
            for k in j..n {
                if sdiag[k] == 0.0 {
                    continue;
                }
                let kk = k + ldr * k;
                let (sin, cos);
                if r[kk].abs() < sdiag[k].abs() {
                    let cotan = r[kk] / sdiag[k];
                    sin = 0.5 / (0.25 + 0.25 * cotan * cotan).sqrt();
                    cos = sin * cotan;
                } else {
                    let tan = sdiag[k] / r[kk];
                    cos = 0.5 / (0.25 + 0.25 * tan * tan).sqrt();
                    sin = cos * tan;
                }
                r[kk] = cos * r[kk] + sin * sdiag[k];
                let temp = cos * wa[k] + sin * qtbpj;
                qtbpj = -sin * wa[k] + cos * qtbpj;
                wa[k] = temp;
                for i in k + 1..n {
                    let ik = i + ldr * k;
                    let temp = cos * r[ik] + sin * sdiag[i];
                    sdiag[i] = -sin * r[ik] + cos * sdiag[i];
                    r[ik] = temp;
                }
            }
        }
        let kk = j + ldr * j;
        sdiag[j] = r[kk];
        r[kk] = x[j];
    }
    let mut nsing = n;
    for j in 0..n {
        if sdiag[j] == 0.0 && nsing == n {
            nsing = j;
        }
        if nsing < n {
            wa[j] = 0.0;
        }
    }
    for k in 0..nsing {
        let j = nsing - k - 1;
        let mut sum = 0.0;
        for i in j + 1..nsing {
            sum += r[i + ldr * j] * wa[i];
        }
        wa[j] = (wa[j] - sum) / sdiag[j];
    }
    for j in 0..n {
        x[ipvt[j]] = wa[j];
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn minimizes_a_one_dimensional_residual() {
        // f(x) = x² − 2 has its least-squares zero at √2.
        let mut x = [1.0];
        let opts = LmdifOptions {
            ftol: 1e-12,
            xtol: 1e-12,
            gtol: 0.0,
            maxfev: 500,
            mode: 1,
            factor: 0.2,
        };
        let res = lmdif(|x, f| f[0] = x[0] * x[0] - 2.0, 1, &mut x, &opts);
        assert!(res.info > 0, "{res:?}");
        assert!((x[0] - 2f64.sqrt()).abs() < 1e-6, "{}", x[0]);
    }
}
