//! A faithful port of the routines of Simbody's `gcvspl.cpp` (f2c translation of Woltring's
//! GCVSPL.FOR, 1985/86) used by `SplineFitter` and `Spline`, for one data column with unit
//! weights. BASIS, PREP, SPLDER and the search in `fit` keep the Fortran's 1-based indices;
//! SPLC and its band routines use 0-based offsets (see the note before `interior`). Either way
//! every floating-point operation and its order are the Fortran's, so the results are
//! bit-identical to OpenSim's.

/// Band matrix `A(lo..=hi, 1..=n)` stored column by column, as in the Fortran.
struct Band {
    lo: isize,
    rows: isize,
    v: Vec<f64>,
}

impl Band {
    fn new(lo: isize, hi: isize, n: usize) -> Band {
        let rows = hi - lo + 1;
        Band {
            lo,
            rows,
            v: vec![0.0; rows as usize * n],
        }
    }
    #[inline]
    fn idx(&self, l: isize, i: isize) -> usize {
        debug_assert!(l >= self.lo && l < self.lo + self.rows && i >= 1);
        ((l - self.lo) + (i - 1) * self.rows) as usize
    }
    #[inline]
    fn get(&self, l: isize, i: isize) -> f64 {
        self.v[self.idx(l, i)]
    }
    #[inline]
    fn set(&mut self, l: isize, i: isize, val: f64) {
        let k = self.idx(l, i);
        self.v[k] = val;
    }
}

#[inline]
fn at(x: &[f64], i: isize) -> f64 {
    x[(i - 1) as usize]
}

/// BASIS: B-spline basis values at the knots (`b(1-m..m-1, n)`); returns their mean |.|.
fn basis(m: isize, n: isize, x: &[f64], b: &mut Band) -> f64 {
    if m == 1 {
        for i in 1..=n {
            b.set(0, i, 1.0);
        }
        return 1.0;
    }
    // q(1-m..m)
    let mut q = vec![0.0; 2 * m as usize];
    let qi = |j: isize| (j + m - 1) as usize;
    let mm1 = m - 1;
    let mp1 = m + 1;
    let m2 = 2 * m;
    for l in 1..=n {
        for j in -mm1..=m {
            q[qi(j)] = 0.0;
        }
        q[qi(mm1)] = 1.0;
        if l != 1 && l != n {
            q[qi(mm1)] = 1.0 / (at(x, l + 1) - at(x, l - 1));
        }
        let arg = at(x, l);
        for i in 3..=m2 {
            let mut ir = mp1 - i;
            let mut v = q[qi(ir)];
            if l < i {
                for j in (l + 1)..=i {
                    let u = v;
                    v = q[qi(ir + 1)];
                    q[qi(ir)] = u + (at(x, j) - arg) * v;
                    ir += 1;
                }
            }
            let j1 = (l - i + 1).max(1);
            let j2 = (l - 1).min(n - i);
            if j1 <= j2 {
                if i < m2 {
                    for j in j1..=j2 {
                        let y = at(x, i + j);
                        let u = v;
                        v = q[qi(ir + 1)];
                        q[qi(ir)] = u + (v - u) * (y - arg) / (y - at(x, j));
                        ir += 1;
                    }
                } else {
                    for j in j1..=j2 {
                        let u = v;
                        v = q[qi(ir + 1)];
                        q[qi(ir)] = (arg - at(x, j)) * u + (at(x, i + j) - arg) * v;
                        ir += 1;
                    }
                }
            }
            let nmip1 = n - i + 1;
            if nmip1 < l {
                for j in nmip1..=(l - 1) {
                    let u = v;
                    v = q[qi(ir + 1)];
                    q[qi(ir)] = (arg - at(x, j)) * u + v;
                    ir += 1;
                }
            }
        }
        for j in -mm1..=mm1 {
            b.set(j, l, q[qi(j)]);
        }
    }
    for i in 1..=mm1 {
        for k in i..=mm1 {
            b.set(-k, i, 0.0);
            b.set(k, n + 1 - i, 0.0);
        }
    }
    let mut bl = 0.0;
    for i in 1..=n {
        for k in -mm1..=mm1 {
            bl += b.get(k, i).abs();
        }
    }
    bl / n as f64
}

/// PREP: the weighted divided-difference matrix `we(-m..m, n)`; returns its mean |.|.
/// `we.v` is used as the Fortran's flat `WE(1..(2m+1)n)`.
fn prep(m: isize, n: isize, x: &[f64], w: &[f64], we: &mut Band) -> f64 {
    let wv = &mut we.v;
    let set = |wv: &mut Vec<f64>, jj: isize, val: f64| wv[(jj - 1) as usize] = val;
    let m2 = 2 * m;
    let mp1 = m + 1;
    let m2m1 = m2 - 1;
    let m2p1 = m2 + 1;
    let nm = n - m;
    let mut f1: f64 = -1.0;
    if m != 1 {
        for i in 2..=m {
            f1 = -f1 * i as f64;
        }
        for i in mp1..=m2m1 {
            f1 *= i as f64;
        }
    }
    let mut i1 = 1;
    let mut i2 = m;
    let mut jm = mp1;
    for j in 1..=n {
        let mut inc = m2p1;
        let f;
        if j > nm {
            f1 = -f1;
            f = f1;
        } else if j < mp1 {
            inc = 1;
            f = f1;
        } else {
            f = f1 * (at(x, j + m) - at(x, j - m));
        }
        if j > mp1 {
            i1 += 1;
        }
        if i2 < n {
            i2 += 1;
        }
        let mut jj = jm;
        let mut ff = f;
        let mut y = at(x, i1);
        let i1p1 = i1 + 1;
        for i in i1p1..=i2 {
            ff /= y - at(x, i);
        }
        set(wv, jj, ff);
        jj += m2;
        let i2m1 = i2 - 1;
        if i1p1 <= i2m1 {
            for l in i1p1..=i2m1 {
                ff = f;
                y = at(x, l);
                for i in i1..=(l - 1) {
                    ff /= y - at(x, i);
                }
                for i in (l + 1)..=i2 {
                    ff /= y - at(x, i);
                }
                set(wv, jj, ff);
                jj += m2;
            }
        }
        ff = f;
        y = at(x, i2);
        for i in i1..=i2m1 {
            ff /= y - at(x, i);
        }
        set(wv, jj, ff);
        jm += inc;
    }
    let mut kl = 1;
    let n2m = m2p1 * n + 1;
    for i in 1..=m {
        let ku = kl + m - i;
        for k in kl..=ku {
            set(wv, k, 0.0);
            set(wv, n2m - k, 0.0);
        }
        kl += m2p1;
    }
    let mut jj = 0;
    let mut el = 0.0;
    for i in 1..=n {
        let wi = at(w, i);
        for _ in 1..=m2p1 {
            jj += 1;
            let k = (jj - 1) as usize;
            wv[k] /= wi;
            el += wv[k].abs();
        }
    }
    el / n as f64
}

// SPLC and the routines it calls (BANDET, BANSOL, TRINV) run once per trial smoothing
// parameter (~70 times per fit) and dominate the cost of a fit. They are written here as
// steps on one column (or row) of the bands, working on the flat column-major storage with
// 0-based column numbers and unsigned offsets, but each step performs exactly the
// Fortran's floating-point operations in the Fortran's order, on the same values, so the
// results are bit-identical. `Work::splc` interleaves steps of routines that do not depend
// on each other (see there).
//
// Layout: in a band of half-width `m` (`e(-m..m, n)`, `2m + 1` rows) the centre of column
// `i` (0-based) is `ci = i*(2m + 1) + m` and, with `s = 2m`,
//   e(l, i)     is at `ci + l`        (l may be negative),
//   e(l, i + k) is at `ci + s*k + (l + k)`, so the anti-diagonal e(-k, i + k) is at
//                `ci + s*k` and e(k, i - k) at `ci - s*k`.
// Each step takes a sub-slice of the band around `ci`, so that when `m` is a compile-time
// constant (see `Work::splc`) all its offsets are constants and its loops unroll.
//
// The loops over columns are split into the edges, where a band is cut off by the first or
// the last column (the Fortran's `min(m, i-1)` / `min(m, n-i)`), and the interior, where
// that bound is `m` itself.

/// The interior `a..b` of `0..n` for a band of half-width `m`, where `min(m, i)` and
/// `min(m, n-1-i)` are both `m` (`a <= b`; empty when `n < 2m + 1`).
#[inline(always)]
fn interior(m: usize, n: usize) -> (usize, usize) {
    let a = m.min(n);
    (a, n.saturating_sub(m).max(a))
}

/// SPLC's `e = b + dp*we`, column `j` (`b` has no rows -m and m). The Fortran fills only
/// the entries inside the matrix; the ones cut off in the first and last `m` columns are
/// never read, so whole columns are filled here.
#[inline(always)]
fn fill_col(e: &mut [f64], b: &[f64], we: &[f64], m: usize, j: usize, dp: f64) {
    let r = 2 * m + 1;
    let ej = &mut e[j * r..(j + 1) * r];
    let wj = &we[j * r..(j + 1) * r];
    let bj = &b[j * (r - 2)..(j + 1) * (r - 2)];
    ej[0] = dp * wj[0];
    for l in 1..r - 1 {
        ej[l] = bj[l - 1] + dp * wj[l];
    }
    ej[r - 1] = dp * wj[r - 1];
}

/// BANDET (LU decomposition of the band matrix `e(-m..m, n)` in place), the step for
/// column `i` (Fortran `i + 1`), with `mi = min(m, i)` and `lm = min(m, n-1-i)`. It
/// finalises `e(0..m, i)` (U) and `e(-l, i+l)` (L).
///
/// `l1` is `e(-1, i)` (when `mi >= 1`), which the step for column `i-1` computed and
/// returned; the step returns `e(-1, i+1)` (when `lm >= 1`). The value is used from a
/// register rather than read back from `e`: the chain of divisions by the pivots runs
/// through it, and reading it back would add a store-to-load delay to every step.
#[inline(always)]
fn bandet_col(e: &mut [f64], m: usize, i: usize, mi: usize, lm: usize, l1: f64) -> f64 {
    let s = 2 * m;
    let ci = i * (s + 1) + m;
    // e(k, i-k) for k <= mi up to e(-l, i+l) for l <= lm.
    let w = &mut e[ci - s * mi..ci + s * lm + 1];
    let c = s * mi; // e(0, i)
    debug_assert!(mi == 0 || w[c - 1].to_bits() == l1.to_bits());
    // (The loops over k below take their k = 1 term, the one with e(-1, i) = l1, first.)
    let mut di = w[c];
    if mi >= 1 {
        di -= l1 * w[c - s];
        for k in 2..mi + 1 {
            di -= w[c - k] * w[c - s * k]; // e(-k, i) * e(k, i-k)
        }
        w[c] = di;
    }
    let mut l1_next = 0.0;
    for l in 1..lm + 1 {
        let mut dl = w[c + s * l]; // e(-l, i+l)
        let km = (m - l).min(mi); // min(m-l, i)
        if km >= 1 {
            let mut du = w[c + l]; // e(l, i)
            du -= l1 * w[c + l - s];
            dl -= w[c + s * l - 1] * w[c - s];
            for k in 2..km + 1 {
                du -= w[c - k] * w[c + l - s * k]; // e(-k, i) * e(l+k, i-k)
                dl -= w[c + s * l - k] * w[c - s * k]; // e(-l-k, l+i) * e(k, i-k)
            }
            w[c + l] = du;
        }
        let v = dl / di;
        w[c + s * l] = v;
        if l == 1 {
            l1_next = v;
        }
    }
    l1_next
}

/// BANSOL (solution with the decomposed band matrix, one right-hand side), forward step
/// for row `i`, `mi = min(m, i)`: `c(i) = y(i) - sum_l e(-l,i) c(i-l)`. (The Fortran's
/// `c(1) = y(1)` is this step with `mi = 0`.) `c1` is `c(i-1)`, the previous step's
/// result, used from a register as in `bandet_col`; returns `c(i)`.
#[inline(always)]
fn bansol_fwd(e: &[f64], y: &[f64], c: &mut [f64], m: usize, i: usize, mi: usize, c1: f64) -> f64 {
    let ci = i * (2 * m + 1) + m;
    let ew = &e[ci - mi..ci + 1];
    let cw = &mut c[i - mi..i + 1];
    debug_assert!(mi == 0 || cw[mi - 1].to_bits() == c1.to_bits());
    let mut d = y[i];
    if mi >= 1 {
        d -= ew[mi - 1] * c1;
    }
    for l in 2..mi + 1 {
        d -= ew[mi - l] * cw[mi - l];
    }
    cw[mi] = d;
    d
}

/// BANSOL, backward step for row `i`, `mi = min(m, n-1-i)`:
/// `c(i) = (c(i) - sum_l e(l,i) c(i+l)) / e(0,i)`. (The Fortran's `c(n) = c(n) / e(0,n)`
/// is this step with `mi = 0`.) `c1` is `c(i+1)`, the previous step's result, used from a
/// register as in `bandet_col`; returns `c(i)`.
#[inline(always)]
fn bansol_bwd(e: &[f64], c: &mut [f64], m: usize, i: usize, mi: usize, c1: f64) -> f64 {
    let ci = i * (2 * m + 1) + m;
    let ew = &e[ci..ci + mi + 1];
    let cw = &mut c[i..i + mi + 1];
    debug_assert!(mi == 0 || cw[1].to_bits() == c1.to_bits());
    let mut d = cw[0];
    if mi >= 1 {
        d -= ew[1] * c1;
    }
    for l in 2..mi + 1 {
        d -= ew[l] * cw[l];
    }
    let v = d / ew[0];
    cw[0] = v;
    v
}

/// TRINV (central bands of the inverse of the decomposed `e`, overwriting `e`), the step
/// for column `i < n-1`, `mi = min(m, n-1-i)`; the Fortran's first step, for column `n-1`,
/// is `e(0, n-1) = 1 / e(0, n-1)`. `un[k]` and `ln[k]` are the Fortran's scratch `e(k, n)`
/// and `e(-k, 1)`: entries outside the band, which nothing else reads (the Fortran zeroes
/// them at the end).
///
/// `d1` is the new `e(0, i+1)`, which the previous step computed and returned; the step
/// returns the new `e(0, i)`. As in `bandet_col`, the value is used from a register.
#[inline(always)]
fn trinv_col(
    e: &mut [f64],
    un: &mut [f64],
    ln: &mut [f64],
    m: usize,
    i: usize,
    mi: usize,
    d1: f64,
) -> f64 {
    let s = 2 * m;
    let ci = i * (s + 1) + m;
    // e(0, i) up to e(0, i+mi).
    let w = &mut e[ci..ci + (s + 1) * mi + 1];
    let un = &mut un[..mi + 1];
    let ln = &mut ln[..mi + 1];
    debug_assert!(w[s + 1].to_bits() == d1.to_bits());
    let mut dd = 1.0 / w[0];
    for k in 1..mi + 1 {
        un[k] = w[k] * dd; // e(k, n) = e(k, i) * dd
        ln[k] = w[s * k]; // e(-k, 1) = e(-k, k+i)
    }
    dd += dd;
    for j in (1..mi + 1).rev() {
        // The k = 1 terms first: e(j-1, i+1) and e(1-j, i+j) are e(0, i+1) = d1 for j = 1.
        let (up1, lo1) = if j == 1 {
            (d1, d1)
        } else {
            (w[s + j], w[s * j + 1])
        };
        let mut du = 0.0;
        let mut dl = 0.0;
        du -= un[1] * up1;
        dl -= ln[1] * lo1;
        for k in 2..mi + 1 {
            du -= un[k] * w[s * k + j]; // e(k, n) * e(j-k, i+k)
            dl -= ln[k] * w[s * j + k]; // e(-k, 1) * e(k-j, i+j)
        }
        w[j] = du; // e(j, i)
        w[s * j] = dl; // e(-j, j+i)
        dd -= un[j] * dl + ln[j] * du;
    }
    let v = dd / 2.0;
    w[0] = v;
    v
}

/// TRINV's trace of `b * e^-1`, the terms of column `i`: `sum_k b(k,i) * e(-k,k+i)` over
/// `k = -mn..=mp` (`mn = min(m, i)`, `mp = min(m, n-1-i)`), added to `dd` one by one.
#[inline(always)]
fn trace_col(b: &[f64], e: &[f64], m: usize, i: usize, mn: usize, mp: usize, dd: &mut f64) {
    let s = 2 * m;
    let ci = i * (s + 1) + m;
    let bw = &b[ci - mn..ci + mp + 1];
    let ew = &e[ci - s * mn..ci + s * mp + 1];
    for t in 0..mn + mp + 1 {
        *dd += bw[t] * ew[s * t];
    }
}

/// SPLC's residual for row `i`: `-y(i) + sum_l b(l,i) c(i+l)` over `l = -mn..=mp`
/// (`mn = min(m-1, i)`, `mp = min(m-1, n-1-i)`), `b` being `(1-m..m-1, n)`.
#[inline(always)]
fn resid(b: &[f64], c: &[f64], y: &[f64], m: usize, i: usize, mn: usize, mp: usize) -> f64 {
    let cb = i * (2 * m - 1) + (m - 1);
    let bw = &b[cb - mn..cb + mp + 1];
    let cw = &c[i - mn..i + mp + 1];
    let mut dt = -y[i];
    for t in 0..mn + mp + 1 {
        dt += bw[t] * cw[t];
    }
    dt
}

/// What every column fitted on the same knots shares: BASIS's `b`, PREP's `we` and the
/// ratio `el` of their mean magnitudes (unit weights).
struct Knots {
    m: usize,
    n: usize,
    wx: Vec<f64>,
    wy: f64,
    el: f64,
    b: Band,
    we: Band,
}

impl Knots {
    fn new(half_order: usize, x: &[f64]) -> Knots {
        let (m, n) = (half_order as isize, x.len() as isize);
        let nu = x.len();
        let wx = vec![1.0; nu];
        let mut b = Band::new(1 - m, m - 1, nu);
        let mut we = Band::new(-m, m, nu);
        let bl = basis(m, n, x, &mut b);
        let el = prep(m, n, x, &wx, &mut we);
        Knots {
            m: half_order,
            n: nu,
            wx,
            wy: 1.0,
            el: el / bl,
            b,
            we,
        }
    }

    /// SPLC's scaled smoothing parameter `dp` for `p`, kept within 1e-15 and 1e15 of
    /// `1/el`, and the `p` it reports (`stat[4]`: 0 or the upper bound when clamped).
    #[inline(always)]
    fn smoothing(&self, p: f64) -> (f64, f64) {
        const EPS: f64 = 1e-15;
        let el = self.el;
        let (mut dp, mut stat4) = (p, p);
        let pel = p * el;
        if pel < EPS {
            dp = EPS / el;
            stat4 = 0.0;
        }
        if pel * EPS > 1.0 {
            dp = 1.0 / (el * EPS);
            stat4 = dp;
        }
        (dp, stat4)
    }
}

/// The end of SPLC: its statistics from the trace `dd` of `b * e^-1`, the scaled
/// parameter `dp` and the residual sum `esn`; returns the criterion of mode `md`.
#[inline(always)]
fn criterion(stat: &mut [f64; 7], md: i32, val: f64, n: usize, dd: f64, dp: f64, esn: f64) -> f64 {
    stat[3] = dd * dp;
    let trn = stat[3] / n as f64;
    let esn = esn / n as f64; // n * k with k = 1 column
    stat[6] = esn / trn;
    stat[1] = stat[6] / trn;
    stat[2] = esn;
    if md.abs() != 3 {
        stat[5] = stat[6] - esn;
        match md.abs() {
            1 => 0.0,
            2 => stat[1],
            _ => (stat[3] - val).abs(),
        }
    } else {
        stat[5] = esn - val * (trn * 2.0 - 1.0);
        stat[5]
    }
}

/// SPLC's `e = b + dp*we`, filled column by column, and BANDET on it. BANDET's step for
/// column `i` reads and writes the columns up to `i+m`, so column `i+m` is filled just
/// before it; after the step, `after(e, i, min(m, i))` runs (BANSOL's forward step for
/// row `i` reads row `i` of L, final by then). `l1` = e(-1, i) passes from step to step in
/// a register (see `bandet_col`).
#[inline(always)]
fn fill_and_bandet(
    e: &mut [f64],
    b: &[f64],
    we: &[f64],
    m: usize,
    n: usize,
    dp: f64,
    mut after: impl FnMut(&mut [f64], usize, usize),
) {
    let (ia, ib) = interior(m, n);
    let mut l1 = 0.0;
    for j in 0..m.min(n) {
        fill_col(e, b, we, m, j, dp);
    }
    for i in 0..ia {
        if i + m < n {
            fill_col(e, b, we, m, i + m, dp);
        }
        l1 = bandet_col(e, m, i, i, m.min(n - 1 - i), l1);
        after(e, i, i);
    }
    for i in ia..ib {
        fill_col(e, b, we, m, i + m, dp);
        l1 = bandet_col(e, m, i, m, m, l1);
        after(e, i, m);
    }
    for i in ib..n {
        l1 = bandet_col(e, m, i, m.min(i), n - 1 - i, l1);
        after(e, i, m.min(i));
    }
}

/// TRINV's backward sweep over the decomposed `e`, with `before(e, i, min(m, n-1-i))`
/// run before its step for column `i` (BANSOL's backward step for row `i` reads U's
/// column `i`, which that step overwrites). `d1` = e(0, i+1) passes from step to step
/// in a register.
#[inline(always)]
fn trinv_sweep(e: &mut [f64], m: usize, n: usize, mut before: impl FnMut(&[f64], usize, usize)) {
    let mut un = [0.0; super::MAX_GCV_HALF_ORDER + 1];
    let mut ln = [0.0; super::MAX_GCV_HALF_ORDER + 1];
    before(e, n - 1, 0);
    let cn = (n - 1) * (2 * m + 1) + m;
    let mut d1 = 1.0 / e[cn];
    e[cn] = d1;
    let nm = n.saturating_sub(m);
    for i in (nm..n - 1).rev() {
        before(e, i, n - 1 - i);
        d1 = trinv_col(e, &mut un, &mut ln, m, i, n - 1 - i, d1);
    }
    for i in (0..nm).rev() {
        before(e, i, m);
        d1 = trinv_col(e, &mut un, &mut ln, m, i, m, d1);
    }
}

/// SPLC for one column.
struct Work<'a> {
    k: &'a Knots,
    y: &'a [f64],
    md: i32,
    val: f64,
    bwe: Band,
    c: Vec<f64>,
    /// stat[1..=6] of the Fortran (index 0 unused).
    stat: [f64; 7],
}

impl<'a> Work<'a> {
    fn new(k: &'a Knots, y: &'a [f64], md: i32, val: f64) -> Work<'a> {
        let m = k.m as isize;
        Work {
            k,
            y,
            md,
            val,
            bwe: Band::new(-m, m, k.n),
            c: vec![0.0; k.n],
            stat: [0.0; 7],
        }
    }

    /// SPLC: fits for smoothing parameter `p`; returns the criterion of mode `md`.
    fn splc(&mut self, p: f64) -> f64 {
        // The same code, compiled with `m` a constant for the usual half-orders (2 for
        // cubic splines) so that the band loops unroll.
        match self.k.m {
            1 => self.splc_m(1, p),
            2 => self.splc_m(2, p),
            3 => self.splc_m(3, p),
            m => self.splc_m(m, p),
        }
    }

    /// SPLC for half-order `m` (== `self.k.m`).
    ///
    /// The Fortran fills `e = b + dp*we`, then runs BANDET, BANSOL (forward, then
    /// backward), TRINV (a backward sweep, then the trace) and the residual sum one after
    /// another. Each of them is one long chain of dependent floating-point operations
    /// (with divisions in BANDET and BANSOL), so here they are interleaved where one does
    /// not need the other's results; every value is still computed by the same
    /// operations, in the same order, from the same inputs:
    /// - column `j` of `e` is filled just before BANDET's step for column `j-m`, the
    ///   first to touch it;
    /// - BANSOL's forward step for row `i` reads `e(-l, i)` (`l = 1..m`, row `i` of L),
    ///   final once BANDET has done column `i-1`;
    /// - BANSOL's backward step for row `i` reads U's column `i`, which TRINV's step for
    ///   column `i` overwrites, so it goes first; neither uses the other's results;
    /// - the trace and the residual sum are independent sums over the columns in order.
    ///
    /// The value on which each step's chain waits for the previous step is passed from
    /// step to step in a register (`l1`, `c1`, `d1`; see `bandet_col`).
    #[inline(always)]
    fn splc_m(&mut self, m: usize, p: f64) -> f64 {
        let k = self.k;
        let n = k.n;
        let (dp, stat4) = k.smoothing(p);
        self.stat[4] = stat4;
        let (b, we, y) = (&k.b.v[..], &k.we.v[..], self.y);
        let (e, c) = (&mut self.bwe.v[..], &mut self.c[..]);

        // BANDET, with BANSOL's forward steps (`c1` = c(i-1)).
        let mut c1 = 0.0;
        fill_and_bandet(e, b, we, m, n, dp, |e, i, mi| {
            c1 = bansol_fwd(e, y, c, m, i, mi, c1);
        });

        // BANSOL's backward steps, with TRINV's backward sweep (`c1` = c(i+1)).
        let mut c1 = 0.0;
        trinv_sweep(e, m, n, |e, i, mi| {
            c1 = bansol_bwd(e, c, m, i, mi, c1);
        });

        // TRINV's trace, with the residual sum.
        let (ia, ib) = interior(m, n);
        let (wx, wy) = (&k.wx[..], k.wy);
        let mut dd = 0.0;
        let mut esn = 0.0;
        let m1 = m - 1;
        for i in 0..ia {
            trace_col(we, e, m, i, i, m.min(n - 1 - i), &mut dd);
            let dt = resid(b, c, y, m, i, m1.min(i), m1.min(n - 1 - i));
            esn += dt * dt * wx[i] * wy;
        }
        for i in ia..ib {
            trace_col(we, e, m, i, m, m, &mut dd);
            let dt = resid(b, c, y, m, i, m1, m1);
            esn += dt * dt * wx[i] * wy;
        }
        for i in ib..n {
            trace_col(we, e, m, i, m.min(i), n - 1 - i, &mut dd);
            let dt = resid(b, c, y, m, i, m1.min(i), m1.min(n - 1 - i));
            esn += dt * dt * wx[i] * wy;
        }
        criterion(&mut self.stat, self.md, self.val, n, dd, dp, esn)
    }
}

/// SPLC for many columns on the same knots at the same smoothing parameter: the band
/// matrix `e = b + dp*we`, its decomposition (BANDET) and the trace of its inverse
/// (TRINV) depend on the knots and `dp` only, so they are computed once for all columns;
/// each column has its own solution (BANSOL) and residual sum. The columns are
/// interleaved (`c[i*lanes + k]` is row `i` of column `k`), so that each step of the
/// solution's dependency chain (a division by a pivot per row) runs for every column at
/// once. Every value is computed by SPLC's operations in SPLC's order.
struct Batch {
    lanes: usize,
    /// The columns' data, interleaved.
    y: Vec<f64>,
    /// Their solutions at the last smoothing parameter, interleaved.
    c: Vec<f64>,
    /// Their residual sums (not yet divided by `n`).
    esn: Vec<f64>,
    e: Band,
}

impl Batch {
    fn new(k: &Knots, ys: &[&[f64]]) -> Batch {
        let lanes = ys.len();
        let mut y = vec![0.0; k.n * lanes];
        for (j, col) in ys.iter().enumerate() {
            for (i, v) in col.iter().enumerate() {
                y[i * lanes + j] = *v;
            }
        }
        let m = k.m as isize;
        Batch {
            lanes,
            y,
            c: vec![0.0; k.n * lanes],
            esn: vec![0.0; lanes],
            e: Band::new(-m, m, k.n),
        }
    }

    /// Column `j`'s solution.
    fn column(&self, j: usize) -> Vec<f64> {
        self.c.iter().skip(j).step_by(self.lanes).copied().collect()
    }

    /// SPLC at `p` for every column: fills `c` and `esn`; returns `dp`, `stat[4]` and
    /// the trace `dd`.
    fn splc(&mut self, k: &Knots, p: f64) -> (f64, f64, f64) {
        match k.m {
            1 => self.splc_m(k, 1, p),
            2 => self.splc_m(k, 2, p),
            3 => self.splc_m(k, 3, p),
            m => self.splc_m(k, m, p),
        }
    }

    #[inline(always)]
    fn splc_m(&mut self, k: &Knots, m: usize, p: f64) -> (f64, f64, f64) {
        let n = k.n;
        let lanes = self.lanes;
        let (dp, stat4) = k.smoothing(p);
        let (b, we) = (&k.b.v[..], &k.we.v[..]);
        let e = &mut self.e.v[..];
        let r = 2 * m + 1;

        // Fill and BANDET, once for all columns.
        fill_and_bandet(e, b, we, m, n, dp, |_, _, _| {});

        // BANSOL forward (`bansol_fwd`): c(i) = y(i) - e(-1,i) c(i-1) - e(-2,i) c(i-2) ...
        let c = &mut self.c[..];
        for i in 0..n {
            let ci = i * r + m;
            let (done, rest) = c.split_at_mut(i * lanes);
            let row = &mut rest[..lanes];
            row.copy_from_slice(&self.y[i * lanes..(i + 1) * lanes]);
            for l in 1..m.min(i) + 1 {
                let el = e[ci - l];
                let prev = &done[(i - l) * lanes..(i - l + 1) * lanes];
                for (d, cp) in row.iter_mut().zip(prev) {
                    *d -= el * *cp;
                }
            }
        }
        // BANSOL backward (`bansol_bwd`): c(i) = (c(i) - e(1,i) c(i+1) - ...) / e(0,i).
        for i in (0..n).rev() {
            let ci = i * r + m;
            let (head, after) = c.split_at_mut((i + 1) * lanes);
            let row = &mut head[i * lanes..];
            for l in 1..m.min(n - 1 - i) + 1 {
                let el = e[ci + l];
                let next = &after[(l - 1) * lanes..l * lanes];
                for (d, cn) in row.iter_mut().zip(next) {
                    *d -= el * *cn;
                }
            }
            let pivot = e[ci];
            for d in row.iter_mut() {
                *d /= pivot;
            }
        }

        // TRINV's backward sweep (after every column's solution: it overwrites U), then
        // its trace.
        trinv_sweep(e, m, n, |_, _, _| {});
        let mut dd = 0.0;
        for i in 0..n {
            trace_col(we, e, m, i, m.min(i), m.min(n - 1 - i), &mut dd);
        }

        // The residual sums (`resid`): -y(i) + sum_l b(l,i) c(i+l), l = -mn..=mp.
        let (wx, wy) = (&k.wx[..], k.wy);
        let m1 = m - 1;
        let mut dt = vec![0.0; lanes];
        self.esn.fill(0.0);
        for i in 0..n {
            let (mn, mp) = (m1.min(i), m1.min(n - 1 - i));
            let cb = i * (2 * m - 1) + m1;
            for (d, yv) in dt.iter_mut().zip(&self.y[i * lanes..(i + 1) * lanes]) {
                *d = -*yv;
            }
            for t in 0..mn + mp + 1 {
                let bv = b[cb - mn + t];
                let row = i - mn + t;
                for (d, cv) in dt.iter_mut().zip(&c[row * lanes..(row + 1) * lanes]) {
                    *d += bv * *cv;
                }
            }
            for (s, d) in self.esn.iter_mut().zip(&dt) {
                *s += *d * *d * wx[i] * wy;
            }
        }
        (dp, stat4, dd)
    }
}

/// The search's constants.
const GOLDEN: f64 = 1.618033983;
const MAX_STEPS: usize = 10_000;
// The C source writes 999999999999999.88; this is the same double.
const P_HUGE: f64 = 999_999_999_999_999.9;

/// GCVSPL for one column, unit weights, modes 1..4 (`md > 0`). Returns the spline
/// coefficients, or None if the parameter search does not terminate in a sane number of
/// steps (the Fortran would loop forever).
#[cfg(test)]
pub(super) fn fit(half_order: usize, x: &[f64], y: &[f64], md: i32, val: f64) -> Option<Vec<f64>> {
    fit_columns(half_order, x, &[y], md, val).pop().flatten()
}

/// GCVSPL for each of the columns `ys` on the knots `x` (each as `fit` alone would give
/// it, bit for bit).
///
/// Woltring's search starts every column at the same smoothing parameter and halves it
/// while the criterion decreases (label 40 of the Fortran), which for interpolating
/// splines (`md = 3`, `val = 0`, OpenSim's ExternalForce) is the whole search: the
/// columns run that phase together, one [`Batch`] step per parameter. A column whose
/// criterion turns up leaves the batch and goes on alone from label 50.
pub(super) fn fit_columns(
    half_order: usize,
    x: &[f64],
    ys: &[&[f64]],
    md: i32,
    val: f64,
) -> Vec<Option<Vec<f64>>> {
    let k = Knots::new(half_order, x);
    let mut out: Vec<Option<Vec<f64>>> = vec![None; ys.len()];
    if ys.is_empty() {
        return out;
    }
    let mut stat = [0.0; 7];
    if md.abs() == 1 {
        // L100 at p = val.
        let mut batch = Batch::new(&k, ys);
        batch.splc(&k, val);
        for (j, o) in out.iter_mut().enumerate() {
            *o = Some(batch.column(j));
        }
        return out;
    }
    // The columns still halving p, with their criterion at the previous parameter.
    let mut active: Vec<usize> = (0..ys.len()).collect();
    let mut batch = Batch::new(&k, ys);
    let mut r1 = 1.0 / k.el;
    let mut r2 = r1 * 2.0;
    let (dp, _, dd) = batch.splc(&k, r2);
    let mut gf2: Vec<f64> = (0..active.len())
        .map(|j| criterion(&mut stat, md, val, k.n, dd, dp, batch.esn[j]))
        .collect();
    let mut steps = 0usize;
    // L40: decrease p while the criterion decreases.
    while !active.is_empty() {
        steps += 1;
        if steps > MAX_STEPS {
            return out; // the active columns stay None
        }
        let (dp, stat4, dd) = batch.splc(&k, r1);
        let mut stay = Vec::with_capacity(active.len());
        let mut stay_gf = Vec::with_capacity(active.len());
        for (j, &col) in active.iter().enumerate() {
            let gf1 = criterion(&mut stat, md, val, k.n, dd, dp, batch.esn[j]);
            if gf1 > gf2[j] {
                let mut w = Work::new(&k, ys[col], md, val);
                out[col] = search_from_l50(&mut w, r1, r2, gf2[j], steps);
            } else if stat4 <= 0.0 {
                // L100 would refit at this same r1: the solution is this step's.
                out[col] = Some(batch.column(j));
            } else {
                stay.push(col);
                stay_gf.push(gf1);
            }
        }
        if stay.len() != active.len() && !stay.is_empty() {
            let cols: Vec<&[f64]> = stay.iter().map(|&c| ys[c]).collect();
            batch = Batch::new(&k, &cols);
        }
        active = stay;
        gf2 = stay_gf;
        r2 = r1;
        r1 /= 2.0;
    }
    out
}

/// The whole search for one column with `Work::splc` only (the Fortran's order of calls,
/// label 40 included): the reference that `fit_columns` is tested against.
#[cfg(test)]
pub(super) fn fit_alone(
    half_order: usize,
    x: &[f64],
    y: &[f64],
    md: i32,
    val: f64,
) -> Option<Vec<f64>> {
    let k = Knots::new(half_order, x);
    let mut w = Work::new(&k, y, md, val);
    if md.abs() == 1 {
        w.splc(val);
        return Some(w.c);
    }
    let mut r1 = 1.0 / k.el;
    let mut r2 = r1 * 2.0;
    let mut gf2 = w.splc(r2);
    let mut steps = 0;
    loop {
        steps += 1;
        if steps > MAX_STEPS {
            return None;
        }
        let gf1 = w.splc(r1);
        if gf1 > gf2 {
            return search_from_l50(&mut w, r1, r2, gf2, steps);
        }
        if w.stat[4] <= 0.0 {
            w.splc(r1);
            return Some(w.c);
        }
        r2 = r1;
        gf2 = gf1;
        r1 /= 2.0;
    }
}

/// The interpolating limit of each column on the knots `x`: SPLC at the smallest
/// smoothing parameter the search can reach (`p·el = 1e-15`, where it clamps), one band
/// decomposition for all columns (see `GcvSpline::interpolating_columns`).
pub(super) fn interpolating_columns(half_order: usize, x: &[f64], ys: &[&[f64]]) -> Vec<Vec<f64>> {
    if ys.is_empty() {
        return Vec::new();
    }
    let k = Knots::new(half_order, x);
    let mut batch = Batch::new(&k, ys);
    batch.splc(&k, 0.0);
    (0..ys.len()).map(|j| batch.column(j)).collect()
}

/// The rest of the search for one column, from label 50 (the criterion rose at `r1`
/// after falling down to `gf2` at `r2`), with `steps` steps already taken.
fn search_from_l50(
    w: &mut Work,
    mut r1: f64,
    mut r2: f64,
    mut gf2: f64,
    mut steps: usize,
) -> Option<Vec<f64>> {
    let mut r3;
    let mut r4;
    let mut gf3;
    let mut gf4;
    let mut tick = || {
        steps += 1;
        steps <= MAX_STEPS
    };
    'l100: {
        // L50/L60: increase p while the criterion decreases.
        r3 = r2 * 2.0;
        loop {
            if !tick() {
                return None;
            }
            gf3 = w.splc(r3);
            if gf3 > gf2 {
                break;
            }
            if w.stat[4] >= P_HUGE {
                break 'l100;
            }
            // (the Fortran also sets r2 = r3 here; it is overwritten before any use)
            gf2 = gf3;
            r3 *= 2.0;
        }
        // L70/L80: golden-section search between r1 and r2.
        r2 = r3;
        let mut alpha = (r2 - r1) / GOLDEN;
        r4 = r1 + alpha;
        r3 = r2 - alpha;
        gf3 = w.splc(r3);
        gf4 = w.splc(r4);
        loop {
            if !tick() {
                return None;
            }
            if gf3 <= gf4 {
                r2 = r4;
                let err = (r2 - r1) / (r1 + r2);
                if err * err + 1.0 == 1.0 || err <= 1e-6 {
                    break;
                }
                r4 = r3;
                gf4 = gf3;
                alpha /= GOLDEN;
                r3 = r2 - alpha;
                gf3 = w.splc(r3);
            } else {
                r1 = r3;
                let err = (r2 - r1) / (r1 + r2);
                if err * err + 1.0 == 1.0 || err <= 1e-6 {
                    break;
                }
                r3 = r4;
                gf3 = gf4;
                alpha /= GOLDEN;
                r4 = r1 + alpha;
                gf4 = w.splc(r4);
            }
        }
        // L90
        r1 = (r1 + r2) / 2.0;
    }
    // L100
    w.splc(r1);
    Some(std::mem::take(&mut w.c))
}

/// Largest buffer `splder` needs (2 * MAX_GCV_HALF_ORDER, plus the unused index 0).
const QLEN: usize = 2 * super::MAX_GCV_HALF_ORDER + 1;

/// SPLDER: the `ider`-th derivative at `t` of the spline of half-order `m` with knots `x`
/// and coefficients `c`, including its natural polynomial continuation outside the knots.
pub(super) fn splder(ider: usize, m: usize, t: f64, x: &[f64], c: &[f64]) -> f64 {
    let m2 = 2 * m as isize;
    let ider = ider as isize;
    let k = m2 - ider;
    if k < 1 {
        return 0.0;
    }
    let m = m as isize;
    let n = x.len() as isize;
    // SEARCH: l = 0 if t < x(1), n if t >= x(n), else x(l) <= t < x(l+1).
    let l = x.partition_point(|&xi| xi <= t) as isize;

    let mut q = [0.0f64; QLEN]; // q(1..=2m)
    let qi = |j: isize| {
        debug_assert!(j >= 1 && j <= m2);
        j as usize
    };
    let tt = t;
    let mp1 = m + 1;
    let npm = n + m;
    let m2m1 = m2 - 1;
    let k1 = k - 1;
    let nk = n - k;
    let lk = l - k;
    let lk1 = lk + 1;
    let mut jl = l + 1;
    let ju = l + m2;
    let mut ii = n - m2;
    let mut ml = -l;
    for j in jl..=ju {
        q[qi(j + ml)] = if j >= mp1 && j <= npm {
            c[(j - m - 1) as usize]
        } else {
            0.0
        };
    }

    if ider > 0 {
        jl -= m2;
        ml += m2;
        for i in 1..=ider {
            jl += 1;
            ii += 1;
            let j1 = jl.max(1);
            let j2 = l.min(ii);
            let mi = m2 - i;
            let mut j = j2 + 1;
            if j1 <= j2 {
                for _ in j1..=j2 {
                    j -= 1;
                    let jm = ml + j;
                    q[qi(jm)] = (q[qi(jm)] - q[qi(jm - 1)]) / (at(x, j + mi) - at(x, j));
                }
            }
            if jl >= 1 {
                continue;
            }
            let i1 = i + 1;
            let mut j = ml + 1;
            if i1 <= ml {
                for _ in i1..=ml {
                    j -= 1;
                    q[qi(j)] = -q[qi(j - 1)];
                }
            }
        }
        for j in 1..=k {
            q[qi(j)] = q[qi(j + ider)];
        }
    }

    if k1 >= 1 {
        for i in 1..=k1 {
            let nki = nk + i;
            let mut ir = k;
            let mut jj = l;
            let ki = k - i;
            let nki1 = nki + 1;
            if l >= nki1 {
                for _ in nki1..=l {
                    q[qi(ir)] = q[qi(ir - 1)] + (tt - at(x, jj)) * q[qi(ir)];
                    jj -= 1;
                    ir -= 1;
                }
            }
            let lk1i = lk1 + i;
            let j1 = lk1i.max(1);
            let j2 = l.min(nki);
            if j1 <= j2 {
                for _ in j1..=j2 {
                    let xjki = at(x, jj + ki);
                    let z = q[qi(ir)];
                    q[qi(ir)] = z + (xjki - tt) * (q[qi(ir - 1)] - z) / (xjki - at(x, jj));
                    ir -= 1;
                    jj -= 1;
                }
            }
            if lk1i <= 0 {
                jj = ki;
                let lk1i1 = 1 - lk1i;
                for _ in 1..=lk1i1 {
                    q[qi(ir)] += (at(x, jj) - tt) * q[qi(ir - 1)];
                    jj -= 1;
                    ir -= 1;
                }
            }
        }
    }

    let mut z = q[qi(k)];
    if ider > 0 {
        for j in k..=m2m1 {
            z *= j as f64;
        }
    }
    z
}
