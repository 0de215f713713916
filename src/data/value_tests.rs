//! `DataArray::value` against answers worked by hand from data.c's
//! `datavalue`: interpolation in 1, 2 and 3 dimensions, regular and
//! explicit coordinates, decreasing ones, and the extrapolation outside the
//! grid (linear for one division, then harmonic towards zero).

use super::*;

fn arr(text: &str) -> DataArray {
    DataArray::parse(text, "t.dat").unwrap()
}

fn near(got: f64, want: f64) {
    assert!(
        (got - want).abs() <= 1e-12 * want.abs().max(1.0),
        "{got} vs {want}"
    );
}

/// 1-D, points 0, 1, 2 holding 1, 2, 5.
const ONE: &str = "1\n0 2 3\n1 2 5\n";

#[test]
fn one_dimension_interpolates_between_points() {
    let a = arr(ONE);
    for (x, want) in [(0.0, 1.0), (0.5, 1.5), (1.0, 2.0), (1.5, 3.5), (2.0, 5.0)] {
        near(a.value(&[x]), want);
    }
}

#[test]
fn one_dimension_extrapolates_one_division_then_tapers() {
    let a = arr(ONE);
    // Below: the line through 1 and 2 down to one division, x = -1.
    near(a.value(&[-0.5]), 0.5);
    near(a.value(&[-1.0]), 0.0);
    // Beyond it: (2*y0 - y1) / (i - x) with i = 0.
    near(a.value(&[-2.0]), 0.0 / 2.0);
    // Above: the line through 2 and 5 up to x = 3 (i = 1, x <= i + 2).
    near(a.value(&[2.5]), 6.5);
    near(a.value(&[3.0]), 8.0);
    // Beyond: (2*y1 - y0) / (x - (i - 1)) = 8 / x.
    near(a.value(&[4.0]), 8.0 / 4.0);
    near(a.value(&[10.0]), 8.0 / 10.0);
}

#[test]
fn below_the_grid_tapers_from_the_first_division() {
    // Values 3, 1: below, 2*3 - 1 = 5 at x = -1, then 5 / -x.
    let a = arr("1 0 1 2 3 1");
    near(a.value(&[-1.0]), 5.0);
    near(a.value(&[-4.0]), 5.0 / 4.0);
}

#[test]
fn a_decreasing_grid_runs_from_its_beginning() {
    // Points at 2, 1, 0 hold 1, 2, 5: the same curve mirrored.
    let a = arr("1 2 0 3 1 2 5");
    near(a.value(&[2.0]), 1.0);
    near(a.value(&[1.5]), 1.5);
    near(a.value(&[0.5]), 3.5);
    near(a.value(&[-1.0]), 8.0);
    near(a.value(&[-6.0]), 8.0 / 8.0);
    near(a.value(&[3.0]), 0.0);
}

#[test]
fn two_dimensions_are_bilinear_with_the_last_fastest() {
    // f(u, v) = 1 + 2u + 10v + uv on u in {0, 1, 2} and v in {0, 4}.
    let mut t = String::from("2\n0 2 3\n0 4 2\n");
    for u in 0..3 {
        for v in [0.0, 4.0] {
            let u = f64::from(u);
            t.push_str(&format!("{}\n", 1.0 + 2.0 * u + 10.0 * v + u * v));
        }
    }
    let a = arr(&t);
    for (u, v) in [(0.0, 0.0), (0.5, 1.0), (1.25, 3.0), (2.0, 4.0), (1.0, 2.0)] {
        near(a.value(&[u, v]), 1.0 + 2.0 * u + 10.0 * v + u * v);
    }
    // Extrapolated (within one division) the bilinear form still holds.
    near(a.value(&[-0.5, 6.0]), 1.0 - 1.0 + 60.0 - 3.0);
}

#[test]
fn three_dimensions_are_trilinear() {
    // f = u + 2v + 4w + uvw on {0, 1}^3 (trilinear, exact in the cube).
    let mut t = String::from("3 0 1 2 0 1 2 0 1 2\n");
    for u in [0.0, 1.0] {
        for v in [0.0, 1.0] {
            for w in [0.0, 1.0] {
                t.push_str(&format!("{} ", u + 2.0 * v + 4.0 * w + u * v * w));
            }
        }
    }
    let a = arr(&t);
    for (u, v, w) in [(0.5, 0.5, 0.5), (0.25, 0.75, 0.1), (1.0, 0.0, 1.0)] {
        near(a.value(&[u, v, w]), u + 2.0 * v + 4.0 * w + u * v * w);
    }
}

#[test]
fn explicit_coordinates_are_searched() {
    // Points 0, 1, 3, 7 holding 0, 10, 20, 60.
    let a = arr("1 0 0 4 0 1 3 7  0 10 20 60");
    near(a.value(&[0.5]), 5.0);
    near(a.value(&[2.0]), 15.0);
    near(a.value(&[3.0]), 20.0);
    near(a.value(&[5.0]), 40.0);
    near(a.value(&[7.0]), 60.0);
    // x counts points: 11 is x = 2 + 8/4 = 4, one division past the end,
    // still on the line through the last two points.
    near(a.value(&[11.0]), 20.0 * (3.0 - 4.0) + 60.0 * (4.0 - 2.0));
    // 15: x = 2 + 12/4 = 5 > 4, so (2*60 - 20) / (5 - 1).
    near(a.value(&[15.0]), 100.0 / 4.0);
    // Below: x = (-0.5 - 0)/1 = -0.5 in the first segment.
    near(a.value(&[-0.5]), -5.0);
}

#[test]
fn decreasing_explicit_coordinates_are_searched_from_the_top() {
    // Points 7, 3, 1, 0 holding 60, 20, 10, 0: the array above reversed.
    let a = arr("1 5 5 4 7 3 1 0  60 20 10 0");
    near(a.value(&[7.0]), 60.0);
    near(a.value(&[5.0]), 40.0);
    near(a.value(&[2.0]), 15.0);
    near(a.value(&[0.5]), 5.0);
    near(a.value(&[0.0]), 0.0);
}

#[test]
fn a_mixed_grid_explicit_then_regular() {
    // u explicit at 0, 10; v regular 0..1 with 2 points; f = u + v.
    let a = arr("2\n0 0 2 0 10\n0 1 2\n0 1\n10 11\n");
    near(a.value(&[5.0, 0.5]), 5.5);
    near(a.value(&[2.5, 0.25]), 2.75);
}

#[test]
fn far_points_extrapolate_as_radiance_on_x86_64() {
    // Beyond a C int of divisions, (int)x is INT_MIN there, so i = 0:
    // (2*y1 - y0) / (x + 1) from the first division.
    let a = arr(ONE);
    let x = 3e9;
    near(a.value(&[x]), (2.0 * 2.0 - 1.0) / (x / 1.0 + 1.0));
    assert!(a.value(&[f64::NAN]).is_nan());
}

#[test]
fn coordinates_are_single_precision_like_radiance() {
    // 0.1 as a float is 0.100000001490116..., so the grid ends there.
    let a = arr("1 0 0.1 2 0 1");
    let end = f64::from(0.1f32);
    near(a.value(&[end]), 1.0);
    assert_ne!(a.value(&[0.1]), 1.0);
}

#[test]
fn weights_within_ftiny_of_zero_are_dropped() {
    // f(u, v) on {0, 1}^2 with rows (1, 2) and (3, 4); at v = 1 the rows
    // give 2 and 4. Far above in u the weights are 1/(-1 - x) and
    // -2/(-1 - x): both kept at x = 2e5, both dropped at x = 2e6.
    let a = arr("2 0 1 2 0 1 2 1 2 3 4");
    near(a.value(&[2e5, 1.0]), 6.0 / (2e5 + 1.0));
    assert_eq!(a.value(&[2e6, 1.0]), 0.0);
    // Decreasing in u: far below the grid (x = 1 - 2e6) the weight of
    // the second row, 1/(x - 0), is dropped and the first's, -2 times
    // that, is kept: 2 * 2 / (2e6 - 1), where rtrace gives 2.000001e-06.
    let a = arr("2 1 0 2 0 1 2 1 2 3 4");
    near(a.value(&[2e6, 1.0]), 4.0 / (2e6 - 1.0));
    // In one dimension nothing is dropped: the first weight is 1.
    near(arr(ONE).value(&[1e8]), 8.0 / 1e8);
}
