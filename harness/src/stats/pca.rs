//! Principal component analysis of 3D tracks: how much of the positional variance each axis
//! carries (paper appendix: X 42 %, Y 35 %, Z 23 %).
//!
//! The covariance is pooled over flights, each centred on its own mean (so the flights' different
//! positions do not count as variance), with `Σ n_f − F` degrees of freedom. Its eigen
//! decomposition `C = Σ_k λ_k v_k v_kᵀ` (nalgebra `SymmetricEigen`) gives the principal
//! components; the **share of axis a** is `Σ_k λ_k·v_k[a]² / Σ_k λ_k`, the eigenvalue-weighted
//! squared loadings. Keeping every component this equals `C_aa / tr C` — each axis' variance over
//! the total — which is what the eigenvectors must reproduce (a test checks that identity).

use nalgebra::{Matrix3, SymmetricEigen, Vector3};

/// Principal components and per-axis shares of the variance.
#[derive(Clone, Debug, PartialEq)]
pub struct AxisShares {
    /// Eigenvalues (variances along the principal components), descending.
    pub eigenvalues: [f64; 3],
    /// Unit eigenvectors, in the order of `eigenvalues`.
    pub components: [[f64; 3]; 3],
    /// Share of the total variance carried by x, y, z (sums to 1).
    pub share: [f64; 3],
}

/// Pooled within-flight covariance of positions; `None` if there are no degrees of freedom.
pub fn pooled_covariance(flights: &[&[[f64; 3]]]) -> Option<Matrix3<f64>> {
    let mut scatter = Matrix3::zeros();
    let mut dof = 0usize;
    for f in flights.iter().filter(|f| !f.is_empty()) {
        let mean = f.iter().map(|p| Vector3::from(*p)).sum::<Vector3<f64>>() / f.len() as f64;
        for p in f.iter() {
            let d = Vector3::from(*p) - mean;
            scatter += d * d.transpose();
        }
        dof += f.len() - 1;
    }
    (dof > 0).then(|| scatter / dof as f64)
}

/// Principal components of `cov` and each axis' share; `None` if the total variance is not
/// positive and finite.
pub fn axis_shares(cov: &Matrix3<f64>) -> Option<AxisShares> {
    let eig = SymmetricEigen::new(*cov);
    let total: f64 = eig.eigenvalues.iter().sum();
    if !(total.is_finite() && total > 0.0) {
        return None;
    }
    let mut order = [0, 1, 2];
    order.sort_by(|&a, &b| eig.eigenvalues[b].total_cmp(&eig.eigenvalues[a]));
    let eigenvalues = order.map(|k| eig.eigenvalues[k]);
    let components = order.map(|k| {
        let v = eig.eigenvectors.column(k);
        [v[0], v[1], v[2]]
    });
    let share = std::array::from_fn(|a| {
        (0..3)
            .map(|k| eigenvalues[k] * components[k][a].powi(2))
            .sum::<f64>()
            / total
    });
    Some(AxisShares {
        eigenvalues,
        components,
        share,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand_distr::{Distribution, StandardNormal};

    /// Six points ±u_k·e_k along the axes rotated 45° about z, with u² = 10, 5, 2.5: mean 0 and
    /// sample covariance (2/5)·u² = 4, 2, 1 along the rotated axes. By hand, C = R·diag(4,2,1)·Rᵀ
    /// has C_xx = C_yy = 4·½ + 2·½ = 3, C_zz = 1, C_xy = (4 − 2)·½ = 1.
    #[test]
    fn exact_covariance_of_a_rotated_cross() {
        let h = std::f64::consts::FRAC_1_SQRT_2;
        let axes = [
            ([h, h, 0.0], 10f64),
            ([-h, h, 0.0], 5.0),
            ([0.0, 0.0, 1.0], 2.5),
        ];
        let mut pts = Vec::new();
        for (e, u2) in axes {
            for s in [1.0, -1.0] {
                pts.push(e.map(|c| s * u2.sqrt() * c));
            }
        }
        let cov = pooled_covariance(&[&pts]).unwrap();
        let want = Matrix3::new(3.0, 1.0, 0.0, 1.0, 3.0, 0.0, 0.0, 0.0, 1.0);
        assert!((cov - want).abs().max() < 1e-12);
        let s = axis_shares(&cov).unwrap();
        for (got, want) in s.eigenvalues.iter().zip([4.0, 2.0, 1.0]) {
            assert!((got - want).abs() < 1e-12);
        }
        let dot = s.components[0][0] * h + s.components[0][1] * h;
        assert!(
            (dot.abs() - 1.0).abs() < 1e-12,
            "first component along (1,1,0)/√2"
        );
        for (got, want) in s.share.iter().zip([3.0 / 7.0, 3.0 / 7.0, 1.0 / 7.0]) {
            assert!((got - want).abs() < 1e-12);
        }
    }

    #[test]
    fn sampled_gaussian_recovers_its_variances_and_flight_offsets_do_not_count() {
        // Independent axes with σ = 2, 1.5, 1 → shares 4, 2.25, 1 over 7.25; two flights far apart.
        let mut rng = crate::rng::stream(9, crate::rng::Domain::Stats, 0);
        let mut flight = |offset: f64| -> Vec<[f64; 3]> {
            (0..20_000)
                .map(|_| {
                    let z: [f64; 3] = std::array::from_fn(|_| StandardNormal.sample(&mut rng));
                    [offset + 2.0 * z[0], 1.5 * z[1] - offset, z[2]]
                })
                .collect()
        };
        let (a, b) = (flight(0.0), flight(100.0));
        let s = axis_shares(&pooled_covariance(&[&a, &b]).unwrap()).unwrap();
        for (got, want) in s.share.iter().zip([4.0 / 7.25, 2.25 / 7.25, 1.0 / 7.25]) {
            assert!((got - want).abs() < 0.01, "{got} vs {want}");
        }
    }

    #[test]
    fn degenerate_data_has_no_shares() {
        assert!(pooled_covariance(&[&[[1.0, 2.0, 3.0]]]).is_none());
        let same = [[1.0, 2.0, 3.0]; 4];
        assert!(axis_shares(&pooled_covariance(&[&same]).unwrap()).is_none());
    }
}
