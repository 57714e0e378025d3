//! Properties of the allocation (Eqs. (3)–(6)) and of the internal force (Eqs. (8)–(9)).

mod common;

use coarm_stick::{
    ArmWrench, ObjectMotion, Wrench, allocate, allocate_into, internal_force, unit_totals_into,
};
use common::{arms, close, gravity, motion, object, orientation};
use nalgebra::Vector3;
use proptest::prelude::*;

fn grasp_totals(out: &[ArmWrench]) -> Vec<Wrench> {
    out.iter().map(|w| w.grasp.total).collect()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    /// Summed over the arms, the allocation satisfies the object's Newton–Euler equation (1),
    /// written here independently in world axes.
    #[test]
    fn sum_satisfies_newton_euler_in_world_axes(
        object in object(), (grasps, xi) in arms(1..=6), motion in motion(), g in gravity(),
    ) {
        let out = allocate(&object, &grasps, &xi, &motion, &g).unwrap();
        let r = motion.orientation.to_rotation_matrix();
        let i_w = r.matrix() * object.inertia() * r.matrix().transpose();
        let (a, w, dw) = (motion.linear_acceleration, motion.angular_velocity, motion.angular_acceleration);
        let m = object.mass();

        // M X'' = Σ F_i + M g
        let sum_f: Vector3<f64> = out.iter().map(|o| o.world.total.force).sum();
        let scale_f = m * a.norm() + m * g.norm() + out.iter().map(|o| o.world.total.force.norm()).sum::<f64>();
        prop_assert!(close(&(m * a), &(sum_f + m * g), 1e-10, scale_f), "{} vs {}", m * a, sum_f + m * g);

        // I_w ω' + ω × (I_w ω) = Σ (N_i + r_i × F_i), r_i = R L_i
        let mut sum_n = Vector3::zeros();
        let mut scale_n = i_w.norm() * (dw.norm() + w.norm_squared());
        for (o, grasp) in out.iter().zip(&grasps) {
            let r_i = r * grasp.offset();
            let (f, n) = (o.world.total.force, o.world.total.moment);
            sum_n += n + r_i.cross(&f);
            scale_n += n.norm() + r_i.norm() * f.norm();
        }
        let lhs = i_w * dw + w.cross(&(i_w * w));
        prop_assert!(close(&lhs, &sum_n, 1e-10, scale_n), "{lhs} vs {sum_n}");
    }

    /// Eq. (9) on the allocation itself (measured = planned, in grasp axes) is zero.
    #[test]
    fn allocation_has_no_internal_force(
        object in object(), (grasps, xi) in arms(1..=6), motion in motion(), g in gravity(),
    ) {
        let out = allocate(&object, &grasps, &xi, &motion, &g).unwrap();
        let internal = internal_force(&object, &grasps, &xi, &motion, &g, &grasp_totals(&out)).unwrap();
        let scale_f: f64 = out.iter().map(|o| o.object.total.force.norm()).sum();
        let scale_n: f64 = out.iter().zip(&grasps)
            .map(|(o, gr)| o.object.total.moment.norm() + gr.offset().norm() * o.object.total.force.norm())
            .sum();
        prop_assert!(internal.force <= 1e-12 * scale_f + 1e-300, "{} vs scale {scale_f}", internal.force);
        prop_assert!(internal.moment <= 1e-12 * scale_n + 1e-300, "{} vs scale {scale_n}", internal.moment);
        prop_assert_eq!(internal.arms.len(), grasps.len());
    }

    /// Statics: F_i = -ξ_i M g and N_i = -r_i × F_i in world axes, no dynamic part.
    #[test]
    fn statics_is_the_share_of_weight(
        object in object(), (grasps, xi) in arms(1..=6), q in orientation(), g in gravity(),
    ) {
        let motion = ObjectMotion::at_rest_in(q);
        let out = allocate(&object, &grasps, &xi, &motion, &g).unwrap();
        let r = q.to_rotation_matrix();
        let m = object.mass();
        for ((o, grasp), &xi_i) in out.iter().zip(&grasps).zip(&xi) {
            let f = -xi_i * m * g;
            let n = -(r * grasp.offset()).cross(&f);
            let scale = m * g.norm() * (1.0 + grasp.offset().norm());
            prop_assert!(close(&o.world.total.force, &f, 1e-12, scale));
            prop_assert!(close(&o.world.total.moment, &n, 1e-12, scale));
            prop_assert_eq!(o.object.dynamic_part, Wrench::default());
            prop_assert_eq!(o.world.total, o.world.static_part);
        }
    }

    /// Permuting the arms only permutes the result (bit for bit).
    #[test]
    fn permuting_arms_permutes_the_result(
        object in object(),
        (grasps, xi, perm) in arms(1..=6).prop_flat_map(|(g, x)| {
            let n = g.len();
            (Just(g), Just(x), Just((0..n).collect::<Vec<_>>()).prop_shuffle())
        }),
        motion in motion(), g in gravity(),
    ) {
        let out = allocate(&object, &grasps, &xi, &motion, &g).unwrap();
        let grasps_p: Vec<_> = perm.iter().map(|&k| grasps[k]).collect();
        let xi_p: Vec<_> = perm.iter().map(|&k| xi[k]).collect();
        let out_p = allocate(&object, &grasps_p, &xi_p, &motion, &g).unwrap();
        for (j, &k) in perm.iter().enumerate() {
            prop_assert_eq!(out_p[j], out[k]);
        }
        // The internal force does not depend on the order either.
        let a = internal_force(&object, &grasps, &xi, &motion, &g, &grasp_totals(&out)).unwrap();
        let b = internal_force(&object, &grasps_p, &xi_p, &motion, &g, &grasp_totals(&out_p)).unwrap();
        for (j, &k) in perm.iter().enumerate() {
            prop_assert_eq!(b.arms[j], a.arms[k]);
        }
    }

    /// Grasp axes = R_ic · object axes; world axes = orientation · object axes; total = static + dynamic.
    #[test]
    fn frames_are_consistent(
        object in object(), (grasps, xi) in arms(1..=6), motion in motion(), g in gravity(),
    ) {
        let out = allocate(&object, &grasps, &xi, &motion, &g).unwrap();
        let q = motion.orientation;
        for (o, grasp) in out.iter().zip(&grasps) {
            let r_ic = grasp.rotation().into_inner();
            let pairs = [
                (o.object.static_part, o.grasp.static_part, o.world.static_part),
                (o.object.dynamic_part, o.grasp.dynamic_part, o.world.dynamic_part),
                (o.object.total, o.grasp.total, o.world.total),
            ];
            for (obj, gr, wo) in pairs {
                for (v, v_grasp, v_world) in [(obj.force, gr.force, wo.force), (obj.moment, gr.moment, wo.moment)] {
                    prop_assert!(close(&v_grasp, &(r_ic * v), 1e-14, v.norm()));
                    prop_assert!(close(&v_world, &(q * v), 1e-14, v.norm()));
                }
            }
            for parts in [o.object, o.grasp, o.world] {
                let sum = parts.static_part + parts.dynamic_part;
                let scale = parts.static_part.force.norm() + parts.dynamic_part.force.norm()
                    + parts.static_part.moment.norm() + parts.dynamic_part.moment.norm();
                prop_assert!(close(&parts.total.force, &sum.force, 1e-14, scale));
                prop_assert!(close(&parts.total.moment, &sum.moment, 1e-14, scale));
            }
        }
    }

    /// A known squeeze between arms 0 and 1 along the line joining their grasp origins:
    /// Eq. (8) returns exactly those forces and Eq. (9) returns |F_c^in| = s.
    #[test]
    fn a_known_squeeze_is_recovered(
        object in object(), (grasps, xi) in arms(2..=6), motion in motion(), g in gravity(),
        s in 0.1..100.0f64,
    ) {
        let (l0, l1) = (grasps[0].offset(), grasps[1].offset());
        prop_assume!((l1 - l0).norm() > 1e-2);
        let u = (l1 - l0).normalize();
        let out = allocate(&object, &grasps, &xi, &motion, &g).unwrap();
        let mut measured = grasp_totals(&out);
        // +s u at grasp 0, -s u at grasp 1 (object axes), both through their own grasp origin:
        // no moment about either origin (ΔN_i = 0), and about the CoM the pair gives
        // L_0 × s u - L_1 × s u = -(L_1 - L_0) × s u = 0 as u ∥ L_1 - L_0: zero net wrench.
        measured[0].force += grasps[0].rotation() * (s * u);
        measured[1].force += grasps[1].rotation() * (-s * u);
        let internal = internal_force(&object, &grasps, &xi, &motion, &g, &measured).unwrap();

        let scale = s + out.iter().map(|o| o.object.total.force.norm() + o.object.total.moment.norm()).sum::<f64>();
        prop_assert!((internal.force - s).abs() <= 1e-12 * scale, "{} vs {s}", internal.force);
        prop_assert!(close(&internal.arms[0].force, &(s * u), 1e-12, scale));
        prop_assert!(close(&internal.arms[1].force, &(-s * u), 1e-12, scale));
        let mut sum_about_com = Vector3::zeros();
        for (k, arm) in internal.arms.iter().enumerate() {
            if k >= 2 {
                prop_assert!(close(&arm.force, &Vector3::zeros(), 1e-12, scale));
            }
            prop_assert!(close(&arm.moment, &Vector3::zeros(), 1e-12, scale * 2.0));
            prop_assert!(close(&arm.moment_about_com, &(arm.moment + grasps[k].offset().cross(&arm.force)), 1e-14, scale * 2.0));
            sum_about_com += arm.moment_about_com;
        }
        // The pair balances about the CoM ...
        prop_assert!(close(&sum_about_com, &Vector3::zeros(), 1e-12, scale * 2.0));
        // ... but Eq. (9) adds magnitudes: ½ s (|L_0 × u| + |L_1 × u|).
        let expected_moment = 0.5 * s * (l0.cross(&u).norm() + l1.cross(&u).norm());
        prop_assert!((internal.moment - expected_moment).abs() <= 1e-12 * scale * 2.0,
            "{} vs {expected_moment}", internal.moment);
    }

    /// The whole-share totals scaled by the shares are the allocation's world totals
    /// (Eq. (3) is linear in ξ_i), and with them the arms satisfy Newton–Euler (the
    /// test above applies to the allocation they reproduce).
    #[test]
    fn unit_totals_times_the_shares_are_the_world_totals(
        object in object(), (grasps, xi) in arms(1..=6), motion in motion(), g in gravity(),
    ) {
        let out = allocate(&object, &grasps, &xi, &motion, &g).unwrap();
        let mut unit = vec![Wrench::default(); grasps.len()];
        unit_totals_into(&object, &grasps, &motion, &g, &mut unit).unwrap();
        for ((o, u), x) in out.iter().zip(&unit).zip(&xi) {
            let (f, n) = (&o.world.total.force, &o.world.total.moment);
            let scale = 1.0 + u.force.norm() + u.moment.norm();
            prop_assert!(close(f, &(u.force * *x), 1e-12, scale), "{f} vs {}", u.force * *x);
            prop_assert!(close(n, &(u.moment * *x), 1e-12, scale), "{n} vs {}", u.moment * *x);
        }
    }

    /// `allocate_into` writes what `allocate` returns, into a reused buffer.
    #[test]
    fn allocate_into_equals_allocate(
        object in object(), (grasps, xi) in arms(1..=6), motion in motion(), g in gravity(),
    ) {
        let out = allocate(&object, &grasps, &xi, &motion, &g).unwrap();
        let mut buffer = vec![ArmWrench { xi: f64::NAN, ..ArmWrench::default() }; grasps.len()];
        allocate_into(&object, &grasps, &xi, &motion, &g, &mut buffer).unwrap();
        prop_assert_eq!(buffer, out);
    }
}
