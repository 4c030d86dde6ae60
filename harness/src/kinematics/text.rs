//! The human-readable output of `harness kinematics`: one labelled line per
//! quantity, lengths in m, angles in degrees.

use robot::{FkSolution, Joints, Pose, PoseReport, Robot, M_PA, POSE_AXES};

use super::map::{MapGrid, MapReport};

/// `[x m, z m, theta deg, psi deg]`.
pub fn pose(x: &Pose) -> String {
    format!(
        "[{:.6} m, {:.6} m, {:.4} deg, {:.4} deg]",
        x[0],
        x[1],
        x[2].to_degrees(),
        x[3].to_degrees()
    )
}

/// Four actuator lengths (m).
pub fn joints(q: &Joints) -> String {
    format!("[{:.6}, {:.6}, {:.6}, {:.6}] m", q[0], q[1], q[2], q[3])
}

/// det J in fixed notation, or scientific near a singularity.
fn det(d: f64) -> String {
    if d.abs() >= 1e-4 {
        format!("{d:.6}")
    } else {
        format!("{d:.3e} (near a Type II singularity)")
    }
}

fn limits(r: &PoseReport) -> String {
    match &r.limits {
        Ok(()) => "limits     within the joint limits".to_string(),
        Err(v) => format!("limits     OUTSIDE: {v}"),
    }
}

fn lines(l: Vec<String>) -> String {
    let mut s = l.join("\n");
    s.push('\n');
    s
}

/// `ik`: actuators, passive joints, spherical angles against their limit.
pub fn ik(robot: &Robot, r: &PoseReport) -> String {
    let p = r.ik.passive.to_array().map(f64::to_degrees);
    let s = r.ik.spherical.map(f64::to_degrees);
    lines(vec![
        format!("pose       {}", pose(&r.x)),
        format!(
            "actuators  q13 = {:.6} m, q23 = {:.6} m, q33 = {:.6} m, q42 = {:.6} m",
            r.ik.q[0], r.ik.q[1], r.ik.q[2], r.ik.q[3]
        ),
        format!(
            "passive    q11 = {:.3}, q12 = {:.3}, q21 = {:.3}, q22 = {:.3}, q31 = {:.3}, q32 = {:.3}, q41 = {:.3} deg",
            p[0], p[1], p[2], p[3], p[4], p[5], p[6]
        ),
        format!(
            "spherical  {:.3}, {:.3}, {:.3} deg (limit {:.1} deg)",
            s[0],
            s[1],
            s[2],
            robot.limits.spherical_max.to_degrees()
        ),
        limits(r),
    ])
}

/// `omega`: the six Omega_ij with the minimum marked, det J.
pub fn omega(r: &PoseReport) -> String {
    let mut l = vec![format!("pose       {}", pose(&r.x))];
    for (k, [i, j]) in M_PA.iter().enumerate() {
        let mark = if k + 1 == r.omega.min_pair {
            "  <- min"
        } else {
            ""
        };
        l.push(format!("Omega_{i}{j}   {:8.3} deg{mark}", r.omega.omega[k]));
    }
    let [i, j] = M_PA[r.omega.min_pair - 1];
    l.push(format!(
        "min Omega  {:.3} deg, pair {} (limbs {i} and {j})",
        r.omega.min, r.omega.min_pair
    ));
    l.push(format!("det J      {}", det(r.omega.det_j)));
    l.push(limits(r));
    lines(l)
}

/// `gravity`: tau_g, or why it is undefined.
pub fn gravity(r: &PoseReport) -> String {
    lines(vec![
        format!("pose       {}", pose(&r.x)),
        match &r.tau_g {
            Ok(t) => format!(
                "tau_g      {:.3} N, {:.3} N, {:.3} N, {:.3} N (positive extends the actuator)",
                t[0], t[1], t[2], t[3]
            ),
            Err(e) => format!("tau_g      undefined: {e}"),
        },
        format!("det J      {}", det(r.omega.det_j)),
        limits(r),
    ])
}

/// `fk`: the pose found from `guess`, its convergence, limits and Omega.
pub fn fk(sol: &FkSolution, guess: &Pose, r: &PoseReport) -> String {
    lines(vec![
        format!("pose       {}", pose(&sol.x)),
        format!(
            "           x = {:.9} m, z = {:.9} m, theta = {:.9} rad, psi = {:.9} rad",
            sol.x[0], sol.x[1], sol.x[2], sol.x[3]
        ),
        format!(
            "converged  in {} iterations, residual {:.3e} m (from guess {})",
            sol.iterations,
            sol.residual,
            pose(guess)
        ),
        limits(r),
        format!(
            "min Omega  {:.3} deg (pair {}), det J {}",
            r.omega.min,
            r.omega.min_pair,
            det(r.omega.det_j)
        ),
    ])
}

/// `map`: the grid, what it says within the joint limits, the files written.
pub fn map(r: &MapReport<'_>) -> String {
    let MapGrid {
        x: a,
        y: b,
        at,
        omega_lim,
    } = r.grid;
    let s = &r.summary;
    let mut l = vec![
        format!(
            "map        min Omega over {} ({} samples) x {} ({} samples), others at {}",
            POSE_AXES[a.coord],
            a.steps,
            POSE_AXES[b.coord],
            b.steps,
            pose(&at)
        ),
        format!(
            "inside     {} of {} cells within the joint limits",
            s.within_limits, s.cells
        ),
    ];
    if let Some(c) = s.lowest {
        l.push(format!(
            "lowest     min Omega {:.3} deg at {} (pair {})",
            c.min_omega,
            pose(&c.x),
            c.min_pair
        ));
    }
    l.push(format!(
        "below      {} cells within limits have min Omega < {omega_lim} deg",
        s.below_omega_lim
    ));
    l.push(format!(
        "det J      {}",
        if s.det_j_changes_sign {
            "changes sign inside the joint limits: a Type II singularity is reachable"
        } else {
            "keeps its sign inside the joint limits"
        }
    ));
    l.push(format!("wrote      {}", r.csv.display()));
    if let Some(png) = r.png {
        l.push(format!("wrote      {}", png.display()));
    }
    lines(l)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn omega_marks_the_minimum_and_names_its_limbs() {
        let r = Robot::paper().pose_report(&Pose::NEUTRAL).unwrap();
        let t = omega(&r);
        assert_eq!(t.lines().count(), 10);
        assert!(t.contains("Omega_24      3.564 deg  <- min"), "{t}");
        assert!(t.contains("pair 5 (limbs 2 and 4)") && t.ends_with("joint limits\n"));
    }

    #[test]
    fn a_pose_outside_the_limits_says_which() {
        let r = Robot::paper()
            .pose_report(&Pose::new(0.0, 0.95, 0.0, 0.0))
            .unwrap();
        let t = ik(&Robot::paper(), &r);
        assert!(t.contains("limits     OUTSIDE: actuator 1"), "{t}");
        assert!(t.contains("(limit 38.0 deg)"));
    }

    #[test]
    fn det_j_near_zero_is_flagged() {
        assert_eq!(det(0.007569), "0.007569");
        assert_eq!(det(-2e-6), "-2.000e-6 (near a Type II singularity)");
    }
}
