//! The shipped three-link wheeled snake: its connection from the general reduction, its
//! curvature, and the displacement per cycle of gaits about (π/2, 0). The engine's ε² series and
//! the simulation are compared with these end to end (tests/cli_geometry.rs); here the crate's
//! own laws: values a hand calculation gives, and invariances the geometry must have.

use std::collections::HashMap;
use twistcar_algebra::{PoissonSeries, Rational, RationalFunction};
use twistcar_geometry::{enclosed_area_over_pi, Connection, CycleDisplacement, GeometryError, ShapeGrid};
use twistcar_model::ModelFile;

fn connection_of(model: &ModelFile) -> Connection {
    Connection::of(&twistcar_model::reduce_general_moving(model).unwrap()).unwrap()
}

fn snake_text() -> &'static str {
    twistcar_shipped::text("wheeled-snake").unwrap()
}

fn snake() -> Connection {
    connection_of(&ModelFile::parse("wheeled-snake", snake_text()).unwrap())
}

fn q(n: i64, d: i64) -> Rational {
    Rational::new(n.into(), d.into())
}

/// Each shape's (cos, sin) at (s1, s2) given by exact cosines and sines.
fn at(c: &Connection, values: [(Rational, Rational); 2]) -> HashMap<String, Rational> {
    c.angles.iter().zip(values).flat_map(|((cn, sn), (cv, sv))| [(cn.clone(), cv), (sn.clone(), sv)]).collect()
}

#[test]
fn the_snakes_connection_and_curvature_at_a_right_angle() {
    let c = snake();
    assert_eq!(c.shapes, ["s1", "s2"]);
    // The middle wheel does not slip: no lateral velocity for any shape rate.
    assert!(c.columns.iter().all(|column| column[1].is_zero()));
    let f = c.curvature().unwrap();
    assert_eq!(c.shown(&f[0]).to_string(), "-(1 - cos_s1*cos_s2 - sin_s1*sin_s2)/(cos_s1 - cos_s2)^2");
    // At (pi/2, 0), by hand from the file's constraint rows on (vx, vy, thetadot, s1dot, s2dot):
    // vy = 0; -vx + thetadot + s1dot = 0; -2 thetadot - s2dot = 0. So thetadot = -s2dot/2 and
    // vx = s1dot - s2dot/2: A_x = -(1, -1/2), A_theta = -(0, -1/2).
    let point = at(&c, [(q(0, 1), q(1, 1)), (q(1, 1), q(0, 1))]);
    let value = |r: &RationalFunction| r.eval_rational(&point).unwrap();
    assert_eq!([value(&c.columns[0][0]), value(&c.columns[1][0])], [q(-1, 1), q(1, 2)]);
    assert_eq!([value(&c.columns[0][2]), value(&c.columns[1][2])], [q(0, 1), q(1, 2)]);
    assert_eq!(f.clone().map(|g| value(&g)), [q(-1, 1), q(-1, 2), q(-1, 2)]);
    // A circle (cos t, sin t) encloses pi: the snake moves pi eps^2 forward per cycle, 1/2 eps^2
    // per unit time (what `gait` found the best one-harmonic gait to do).
    let area = enclosed_area_over_pi([&PoissonSeries::cos(1), &PoissonSeries::sin(1)], ["s1", "s2"]).unwrap();
    let d = CycleDisplacement::new(&f, &point, area, "s1 = pi/2, s2 = 0").unwrap();
    assert_eq!(d.per_cycle, [q(1, 1), q(1, 2), q(1, 2)]);
    assert_eq!(d.mean_velocity[0], q(1, 2));
    // Reversed, the gait moves the snake back.
    let back = enclosed_area_over_pi([&PoissonSeries::sin(1), &PoissonSeries::cos(1)], ["s1", "s2"]).unwrap();
    assert_eq!(CycleDisplacement::new(&f, &point, back, "").unwrap().per_cycle, [q(-1, 1), q(-1, 2), q(-1, 2)]);
    // On the straight snake the curvature is not defined: refused, naming the point.
    let straight = at(&c, [(q(1, 1), q(0, 1)), (q(1, 1), q(0, 1))]);
    let e = CycleDisplacement::new(&f, &straight, q(1, 1), "s1 = 0, s2 = 0").unwrap_err();
    assert!(matches!(e, GeometryError::Singular { .. }), "{e}");
}

#[test]
fn recombined_constraints_and_other_inertias_give_the_same_geometry() {
    let c = snake();
    // The same constraints written as other combinations of the rows (row 2 + row 1, 3 * row 3 - row 1).
    let recombined = snake_text().replace(
        r#"  ["-sin(s1)", "cos(s1)", "1 + cos(s1)", "1", "0"],
  ["-sin(s2)", "cos(s2)", "-1 - cos(s2)", "0", "-1"],"#,
        r#"  ["-sin(s1)", "cos(s1) + 1", "1 + cos(s1)", "1", "0"],
  ["-3*sin(s2)", "3*cos(s2) - 1", "-3 - 3*cos(s2)", "0", "-3"],"#,
    );
    assert_ne!(recombined, snake_text(), "the rows were found and replaced");
    let other = connection_of(&ModelFile::parse("recombined", &recombined).unwrap());
    assert_eq!(other.columns, c.columns);
    assert_eq!(other.curvature().unwrap(), c.curvature().unwrap());
    // The links' inertia j and a scaled mass matrix do not enter a kinematic vehicle's motion.
    let heavier = snake_text().replace("j = \"1/3\"", "j = \"7\"").replace("[\"3\", \"0\"", "[\"30\", \"0\"");
    let heavier = connection_of(&ModelFile::parse("heavier", &heavier).unwrap());
    assert_eq!(heavier.columns, c.columns);
    assert!(c.parameters().is_empty(), "{:?}", c.parameters());
}

#[test]
fn the_sampled_fields_are_the_exact_functions_off_the_singular_set() {
    let c = snake();
    let f = c.curvature().unwrap();
    let grid = ShapeGrid::sample(&c, &f, (-2.0, 2.0), 9).unwrap();
    for (i, &a) in grid.axis.iter().enumerate() {
        for (k, &b) in grid.axis.iter().enumerate() {
            let exact = -(1.0 - (a - b).cos()) / (a.cos() - b.cos()).powi(2);
            let v = grid.curvature[0][i][k];
            if (a + b).abs() < 1e-12 {
                assert!(v.is_nan(), "singular at ({a}, {b}): {v}");
            } else if (a - b).abs() < 1e-12 {
                // 0/0 as written: the limit -1/(2 sin^2 a), from beside the point.
                assert!((v + 0.5 / a.sin().powi(2)).abs() < 1e-7, "({a}, {b}): {v}");
            } else {
                assert!((v - exact).abs() < 1e-12 * exact.abs().max(1.0), "({a}, {b}): {v} vs {exact}");
            }
        }
    }
    // F_y's written denominator (cos s1 + 1)(cos s1 - cos s2)(cos s2 + 1), expanded, leaves a
    // rounding residue instead of 0 on s1 = s2 at most points of a fine grid (the pictures
    // showed white cells there): every diagonal point takes the limit -1/(2 (1 + cos s) sin s).
    let fine = ShapeGrid::sample(&c, &f, (-3.0, 3.0), 61).unwrap();
    for (i, &a) in fine.axis.iter().enumerate() {
        if a.abs() < 1e-9 {
            continue;
        }
        let limit = -1.0 / (2.0 * (1.0 + a.cos()) * a.sin());
        let v = fine.curvature[1][i][i];
        assert!((v - limit).abs() < 1e-6 * limit.abs().max(1.0), "F_y at s1 = s2 = {a}: {v} vs {limit}");
    }
}
