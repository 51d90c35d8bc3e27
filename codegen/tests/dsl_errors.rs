//! Every error the model language reports, rendered as a compiler would show
//! it (message, line and underline), pinned in snapshots: the words must say
//! what is wrong and how to fix it, and the underline must sit on the cause.

use codegen::dsl::parse_model;

/// A small valid model; each case edits one line of it.
const BASE: &str = r#"
pub struct Rig;
params { kc: 58 MN/m, zeta: 0.1 }
body frame: fixed at (0, 0.978 m, 0.480 m) {
    marker column at (0.3 m, 0, 0.1 m) rotated (0, -90 deg, 0);
    marker seat at (0.335 m, 0, 0);
}
body wedge {
    mass: 21.6 kg,
    inertia: (0.08, 0.103, 0.102) kg m2,
    at: (0.335 m, 0.978 m, 0.567 m),
    marker bottom at (0, 0, -0.05 m);
    marker a1 at (0.05 m, 0.05 m, 0.05 m);
}
spring seat: bushing(frame.seat -> wedge.bottom) {
    k: (479 kN/m, 479 kN/m, 585 kN/m, 12 kN m/rad, 12 kN m/rad, 5 kN m/rad),
}
contact column: point_plane(wedge.[a1] -> frame.column) {
    preset: wedge_side_frame,
    kc: kc,
}
output wedge_z = wedge.z;
"#;

/// The model with `from` replaced by `to` (which must occur once).
fn edit(from: &str, to: &str) -> String {
    assert_eq!(
        BASE.matches(from).count(),
        1,
        "`{from}` must occur once in the base model"
    );
    BASE.replace(from, to)
}

/// Parses `source` and renders every error like rustc: message, location, underline.
fn errors(source: &str) -> String {
    let tokens: proc_macro2::TokenStream = source.parse().expect("the source is valid Rust tokens");
    let err = parse_model(tokens).expect_err("the model should be rejected");
    let lines: Vec<&str> = source.lines().collect();
    let mut out = String::new();
    for e in err {
        let span = e.span();
        let (start, end) = (span.start(), span.end());
        let text = lines[start.line - 1];
        let width = if end.line == start.line {
            end.column.saturating_sub(start.column).max(1)
        } else {
            text.len() - start.column
        };
        out.push_str(&format!(
            "error: {e}\n --> {}:{}\n  | {text}\n  | {}{}\n",
            start.line,
            start.column + 1,
            " ".repeat(start.column),
            "^".repeat(width)
        ));
    }
    out
}

macro_rules! case {
    ($name:ident, $source:expr) => {
        #[test]
        fn $name() {
            insta::assert_snapshot!(stringify!($name), errors(&$source));
        }
    };
}

#[test]
fn the_base_model_is_valid() {
    let tokens: proc_macro2::TokenStream = BASE.parse().expect("tokens");
    parse_model(tokens).expect("the base model parses");
}

// The error cases of issue 3.
case!(
    unknown_body,
    edit("bushing(frame.seat", "bushing(frme.seat")
);
case!(unknown_marker, edit("-> wedge.bottom", "-> wedge.botom"));
case!(
    unknown_body_in_output,
    edit("wedge_z = wedge.z", "wedge_z = wedg.z")
);
case!(duplicate_body, edit("body wedge {", "body frame {"));
case!(duplicate_marker, edit("marker a1 at", "marker bottom at"));
case!(duplicate_element, edit("contact column:", "contact seat:"));
case!(duplicate_param, edit("zeta: 0.1", "kc: 0.1"));
case!(duplicate_output, format!("{BASE}output wedge_z = wedge.x;"));
case!(
    duplicate_field,
    edit("    mass: 21.6 kg,", "    mass: 21.6 kg, mass: 22 kg,")
);
case!(missing_mass, edit("    mass: 21.6 kg,\n", ""));
case!(
    missing_inertia,
    edit("    inertia: (0.08, 0.103, 0.102) kg m2,\n", "")
);
case!(zero_mass, edit("mass: 21.6 kg", "mass: 0 kg"));
case!(negative_mass, edit("mass: 21.6 kg", "mass: -21.6 kg"));
case!(
    element_between_a_body_and_itself,
    edit(
        "bushing(frame.seat -> wedge.bottom)",
        "bushing(wedge.a1 -> wedge.bottom)"
    )
);
case!(unit_that_does_not_fit, edit("kc: kc,", "kc: 58 mm,"));
case!(unknown_contact_field, edit("kc: kc,", "kn: kc,"));

// Units and dimensions.
case!(
    position_without_unit,
    edit(
        "marker seat at (0.335 m, 0, 0)",
        "marker seat at (0.335, 0, 0)"
    )
);
case!(
    unit_inside_and_after_parentheses,
    edit(
        "(0.08, 0.103, 0.102) kg m2",
        "(0.08 kg m2, 0.103, 0.102) kg m2"
    )
);
case!(
    adding_a_length_to_a_mass,
    edit("mass: 21.6 kg", "mass: 21.6 kg + 1 m")
);
case!(parameter_named_like_a_unit, edit("zeta: 0.1", "m: 0.1"));
case!(
    parameter_default_uses_a_parameter,
    edit("zeta: 0.1", "zeta: kc * 1 m/N")
);
case!(unknown_unit_suffix, edit("zeta: 0.1", "zeta: 5furlong"));
case!(
    wrong_number_of_values,
    edit(
        "k: (479 kN/m, 479 kN/m, 585 kN/m, 12 kN m/rad, 12 kN m/rad, 5 kN m/rad)",
        "k: (479 kN/m, 479 kN/m, 585 kN/m)"
    )
);
case!(
    rotational_stiffness_given_as_linear,
    edit(
        "12 kN m/rad, 12 kN m/rad, 5 kN m/rad",
        "12 kN/m, 12 kN m/rad, 5 kN m/rad"
    )
);
case!(
    square_root_of_a_negative_number,
    edit("mass: 21.6 kg", "mass: sqrt(-4) * 1 kg")
);
case!(unknown_name, edit("kc: kc,", "kc: kcc,"));

// Bodies, joints, contacts.
case!(
    unknown_body_field,
    edit("    mass: 21.6 kg,", "    weight: 21.6 kg,")
);
case!(
    impossible_inertia,
    edit("(0.08, 0.103, 0.102) kg m2", "(0.08, 0.103, 0.5) kg m2")
);
case!(
    unspun_marker_on_a_body_that_does_not_spin,
    edit(
        "marker a1 at (0.05 m, 0.05 m, 0.05 m);",
        "marker a1 at (0.05 m, 0.05 m, 0.05 m) unspun;"
    )
);
case!(
    rotation_order_repeats_an_axis,
    edit(
        "    mass: 21.6 kg,",
        "    mass: 21.6 kg, joint: free(z, z, y),"
    )
);
case!(
    unknown_preset,
    edit("preset: wedge_side_frame", "preset: wedge_sideframe")
);
case!(
    contact_without_preset_misses_law_parameters,
    edit("    preset: wedge_side_frame,\n", "")
);
case!(
    coordinate_outside_an_output,
    edit("mass: 21.6 kg", "mass: wedge.z * 1 kg/m")
);
case!(
    sum_matches_nothing,
    format!("{BASE}output f = sum(wdge*.fz);")
);
case!(
    unknown_output_field,
    edit("wedge_z = wedge.z", "wedge_z = wedge.height")
);
case!(slip_of_a_spring, format!("{BASE}output s = seat.slip;"));
case!(
    slip_of_an_unknown_contact,
    format!("{BASE}output s = colum.slip;")
);
case!(
    ground_with_a_mass,
    format!("{BASE}body ground {{ mass: 5 kg, marker m0 at (0, 0, 0); }}")
);

// Templates.
const TEMPLATE: &str = r#"
template wedge(s: side, e: end) {
    body wedge {
        mass: 21.6 kg, inertia: (0.08, 0.103, 0.102) kg m2, at: (e * 0.335 m, s * 0.978 m, 0.567 m),
        marker bottom at (0, 0, 0);
    }
    spring seat: bushing(side_frame[s].seat -> wedge.bottom) {
        k: (479 kN/m, 479 kN/m, 585 kN/m, 12 kN m/rad, 12 kN m/rad, 5 kN m/rad),
    }
}
"#;
case!(
    tag_of_the_wrong_kind,
    format!("{BASE}{TEMPLATE}instance w = wedge(front, front);")
);
case!(
    wrong_number_of_arguments,
    format!("{BASE}{TEMPLATE}instance w = wedge(left);")
);
case!(
    unknown_template,
    format!("{BASE}{TEMPLATE}instance w = wegde(left, front);")
);
case!(
    error_inside_an_instance,
    format!("{BASE}{TEMPLATE}instance w = wedge(left, front);")
);
case!(duplicate_instance, format!("{BASE}{TEMPLATE}body side_frame_left: fixed at (0, 0, 0) {{ marker seat at (0, 0, 0); }} instance w = wedge(left, front); instance w = wedge(left, rear);"));
case!(not_a_tag_in_a_declared_name, format!("{BASE}template shifted(x: length) {{ body b[x] {{ mass: 1 kg, inertia: (1, 1, 1) kg m2, at: (x, 0, 0) }} }} instance s1 = shifted(3 m);"));
case!(declared_tags_that_give_one_name_twice, format!("{BASE}template twin(s: side) {{ body b[s] {{ mass: 1 kg, inertia: (1, 1, 1) kg m2, at: (0, 0, 0) }} body b_left {{ mass: 1 kg, inertia: (1, 1, 1) kg m2, at: (0, 0, 0) }} }} instance t = twin(left);"));
case!(template_instancing_itself, format!("{BASE}template a(x: length) {{ instance inner = b(x); }} template b(y: length) {{ instance again = a(y); }} instance top = a(1 m);"));
case!(argument_of_the_wrong_quantity, format!("{BASE}template shifted(x: length) {{ body b {{ mass: 1 kg, inertia: (1, 1, 1) kg m2, at: (x, 0, 0) }} }} instance s1 = shifted(3 kg);"));
case!(not_a_tag, format!("{BASE}template shifted(x: length) {{ body b {{ mass: 1 kg, inertia: (1, 1, 1) kg m2, at: (x, 0, 0), marker m at (0, 0, 0); }} spring k: bushing(ground -> b.m[x]) {{ k: (1 N/m, 1 N/m, 1 N/m, 0, 0, 0) }} }} instance s1 = shifted(3 m);"));
case!(
    item_not_allowed_in_a_template,
    format!("{BASE}template t1(x: length) {{ params {{ a: 1 }} }}")
);
case!(unknown_item, format!("{BASE}bogie b {{ }}"));
case!(missing_struct, "params { a: 1 }");

// Robustness.
case!(unit_word_used_as_a_name, edit("kc: kc,", "kc: kg,"));
case!(
    implausible_powers_of_a_unit,
    edit("mass: 21.6 kg", "mass: 21.6 kg * (1 m)^8 * (1 m)^8")
);
case!(template_with_an_unknown_kind_is_reported_once, format!("{BASE}template shifted(x: lenght) {{ body b {{ mass: 1 kg, inertia: (1, 1, 1) kg m2, at: (x, 0, 0) }} }} instance s1 = shifted(3 m); instance s2 = shifted(4 m);"));
case!(
    unknown_element_law,
    format!("{BASE}element wr: wheel_rial(ground -> wedge) {{ params: (1, 2) }}")
);

/// A two-link arm on the base model's frame: a revolute joint, then a
/// prismatic one on its tip.
const ARM: &str = r#"
body arm {
    mass: 2 kg,
    inertia: (0.1, 0.1, 0.02) kg m2,
    at: (0, 0, -0.3 m),
    joint: revolute(frame.seat, axis y) angle 10 deg,
    marker tip at (0, 0, -0.3 m);
}
body hand {
    mass: 0.5 kg,
    inertia: (0, 0, 0) kg m2,
    at: (0, 0, -0.1 m),
    joint: prismatic(arm.tip, axis z) position 5 mm,
}
"#;

/// The base model with the arm, `from` replaced by `to` in the arm.
fn arm(from: &str, to: &str) -> String {
    assert_eq!(
        ARM.matches(from).count(),
        1,
        "`{from}` must occur once in the arm"
    );
    format!("{BASE}{}", ARM.replace(from, to))
}

#[test]
fn the_base_model_with_the_arm_is_valid() {
    let tokens: proc_macro2::TokenStream = format!("{BASE}{ARM}").parse().expect("tokens");
    parse_model(tokens).expect("the arm parses");
}

// Revolute and prismatic joints.
case!(joint_cycle, arm("revolute(frame.seat", "revolute(hand"));
case!(
    joint_to_an_unknown_marker,
    arm("revolute(frame.seat", "revolute(frame.sea")
);
case!(
    joint_to_an_unknown_body,
    arm("revolute(frame.seat", "revolute(frme.seat")
);
case!(joint_to_itself, arm("prismatic(arm.tip", "prismatic(hand"));
case!(joint_axis_that_is_not_an_axis, arm("axis y", "axis w"));
case!(
    joint_axis_that_is_not_a_unit_vector,
    arm("axis y", "axis (1, 1, 0)")
);
case!(
    joint_without_axis,
    arm("revolute(frame.seat, axis y)", "revolute(frame.seat)")
);
case!(
    joint_angle_of_the_wrong_quantity,
    arm("angle 10 deg", "angle 10 mm")
);
case!(
    prismatic_joint_with_an_angle,
    arm("position 5 mm", "angle 5 deg")
);
case!(
    jointed_body_with_a_velocity,
    arm(
        "    at: (0, 0, -0.3 m),",
        "    at: (0, 0, -0.3 m), velocity: (0, 0, 0),"
    )
);
case!(
    jointed_body_with_a_negative_inertia,
    arm("(0, 0, 0) kg m2", "(0, -1, 0) kg m2")
);
case!(jointed_body_without_mass, arm("    mass: 0.5 kg,\n", ""));
case!(
    joint_field_of_the_other_kind,
    format!("{BASE}{ARM}output reach = hand.angle;")
);

// Parameter ranges (`in [low, high]`).
#[test]
fn a_parameter_range_is_kept_in_si() {
    let tokens: proc_macro2::TokenStream = edit(
        "zeta: 0.1 }",
        "zeta: 0.1 in [0, 0.5], angle: 45 deg in [30 deg, 60 deg] }",
    )
    .parse()
    .expect("tokens");
    let model = parse_model(tokens).expect("ranges parse");
    let angle = &model.params[model.param_index("angle").unwrap()];
    let (lo, hi) = angle.bounds.expect("a range");
    assert!((lo - 30f64.to_radians()).abs() < 1e-15 && (hi - 60f64.to_radians()).abs() < 1e-15);
    assert_eq!(
        angle.written, "45 deg",
        "the written default leaves the range out"
    );
    assert_eq!(
        model.params[model.param_index("zeta").unwrap()].bounds,
        Some((0.0, 0.5))
    );
    // Without a declared range a stiffness cannot be negative, a length
    // takes either sign.
    let kc = &model.params[model.param_index("kc").unwrap()];
    assert_eq!(kc.bounds, Some((0.0, f64::MAX)));
    assert_eq!(kc.bounds_written, ">= 0");
    let tokens: proc_macro2::TokenStream =
        edit("zeta: 0.1 }", "zeta: 0.1, offset: -2 mm, cargo: 5 kg }")
            .parse()
            .expect("tokens");
    let model = parse_model(tokens).expect("parses");
    assert_eq!(
        model.params[model.param_index("offset").unwrap()].bounds,
        None
    );
    assert_eq!(
        model.params[model.param_index("cargo").unwrap()].bounds_written,
        "> 0"
    );
}
case!(
    a_mass_parameter_cannot_default_to_zero_without_a_range,
    edit("zeta: 0.1 }", "zeta: 0.1, cargo: 0 kg }")
);
case!(
    parameter_default_outside_its_range,
    edit("kc: 58 MN/m,", "kc: 58 MN/m in [1 MN/m, 10 MN/m],")
);
case!(
    parameter_range_in_the_wrong_unit,
    edit("kc: 58 MN/m,", "kc: 58 MN/m in [1 MN/m, 100 mm],")
);
case!(
    parameter_range_upside_down,
    edit("kc: 58 MN/m,", "kc: 58 MN/m in [100 MN/m, 1 MN/m],")
);
case!(
    parameter_range_not_constant,
    edit("zeta: 0.1 }", "zeta: 0.1 in [0, kc / (1 MN/m)] }")
);
case!(
    parameter_range_without_brackets,
    edit("zeta: 0.1 }", "zeta: 0.1 in 0 .. 1 }")
);

// Named constants (`const name = value;`).
case!(
    constant_using_a_parameter,
    format!("{BASE}const stiff = 2 * kc;")
);
case!(
    constant_named_like_a_parameter,
    format!("{BASE}const kc = 1 MN/m;")
);
case!(
    constant_declared_twice,
    format!("{BASE}const a = 1 m; const a = 2 m;")
);
case!(
    constant_inside_a_template,
    format!("{BASE}template t1(x: length) {{ const a = 1 m; }}")
);
case!(constant_named_like_a_unit, format!("{BASE}const mm = 1 m;"));
