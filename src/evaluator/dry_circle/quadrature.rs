//! The 15-point Gauss–Kronrod rule and its embedded 7-point Gauss–Legendre rule on [−1, 1]
//! (the constants of QUADPACK's `qk15`, Piessens et al. 1983): the Kronrod rule integrates
//! polynomials of degree ≤ 22 exactly, the Gauss rule those of degree ≤ 13, and
//! |K15 − G7| estimates the error of G7 (a bound on K15's, which is far smaller for smooth
//! integrands).

/// Kronrod nodes x_k ≥ 0 (the rule uses ±x_k); the odd-indexed ones are the Gauss nodes.
pub(super) const NODES: [f64; 8] = [
    0.991_455_371_120_812_6,
    0.949_107_912_342_758_5,
    0.864_864_423_359_769_1,
    0.741_531_185_599_394_4,
    0.586_087_235_467_691_1,
    0.405_845_151_377_397_2,
    0.207_784_955_007_898_5,
    0.0,
];

/// Kronrod weights of `NODES`.
pub(super) const KRONROD: [f64; 8] = [
    0.022_935_322_010_529_22,
    0.063_092_092_629_978_55,
    0.104_790_010_322_250_18,
    0.140_653_259_715_525_92,
    0.169_004_726_639_267_9,
    0.190_350_578_064_785_4,
    0.204_432_940_075_298_9,
    0.209_482_141_084_727_83,
];

/// Gauss weights of the odd-indexed `NODES` (x_1, x_3, x_5 and the centre x_7).
pub(super) const GAUSS: [f64; 4] =
    [0.129_484_966_168_869_7, 0.279_705_391_489_276_7, 0.381_830_050_505_118_9, 0.417_959_183_673_469_4];

/// The 15 abscissae of the rule on [a, b], in increasing order.
pub(super) fn abscissae(a: f64, b: f64) -> [f64; 15] {
    let (c, h) = (0.5 * (a + b), 0.5 * (b - a));
    let mut x = [c; 15];
    for k in 0..7 {
        x[k] = c - h * NODES[k];
        x[14 - k] = c + h * NODES[k];
    }
    x
}

/// (K15, G7) of f on [a, b] from its values at [`abscissae`]`(a, b)`.
pub(super) fn rules(a: f64, b: f64, f: &[f64; 15]) -> (f64, f64) {
    let h = 0.5 * (b - a);
    let (mut k, mut g) = (KRONROD[7] * f[7], GAUSS[3] * f[7]);
    for j in 0..7 {
        let pair = f[j] + f[14 - j];
        k += KRONROD[j] * pair;
        if j % 2 == 1 {
            g += GAUSS[j / 2] * pair;
        }
    }
    (k * h, g * h)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_rules_integrate_polynomials_of_their_degree_exactly() {
        // ∫_0^1 x^d dx = 1/(d+1): K15 up to degree 22, G7 up to 13; G7 misses degree 14.
        let at = abscissae(0.0, 1.0);
        for d in 0..=22 {
            let f = at.map(|x| x.powi(d));
            let (k, g) = rules(0.0, 1.0, &f);
            let exact = 1.0 / f64::from(d + 1);
            assert!((k - exact).abs() < 1e-15, "K15, degree {d}: {k} vs {exact}");
            if d <= 13 {
                assert!((g - exact).abs() < 1e-15, "G7, degree {d}: {g} vs {exact}");
            } else if d == 14 {
                assert!((g - exact).abs() > 1e-9, "G7 is not exact at degree 14");
            }
        }
    }

    #[test]
    fn an_analytic_integrand_converges_to_rounding() {
        // ∫_0^{1/2} e^x dx = e^{1/2} − 1.
        let at = abscissae(0.0, 0.5);
        let (k, g) = rules(0.0, 0.5, &at.map(f64::exp));
        let exact = 0.5f64.exp() - 1.0;
        assert!((k - exact).abs() < 1e-16 && (g - exact).abs() < 1e-15, "{k} {g} {exact}");
    }
}
