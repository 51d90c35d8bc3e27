//! Force elements: their local kinematics (the inputs of the runtime laws),
//! the wrenches they apply to bodies, and the named outputs.

use super::kinematics::{frame, BodyKin, FrameKin, StateLayout};
use super::vec3::{self, V3};
use super::{CompileError, Ctx, LawCall, LawKind, ARG_W};
use crate::expr::ExprId;
use crate::ir::{Coord, ElementKind, Expr, Generic, PointPlane, Spring};
use model_core::laws::{
    CONTACT_LAW_PARAMS, ELEMENT_KINEMATIC_INPUTS, ELEMENT_OUTPUTS, POINT_PLANE_KINEMATIC_INPUTS,
    POINT_PLANE_OUTPUTS,
};
use model_core::presets::STICK_DEFORMATION;

/// Everything the force elements contribute.
pub(crate) struct Forces {
    /// Net force on each body (reference frame).
    pub force: Vec<V3>,
    /// Net moment on each body about its c.g. (reference frame).
    pub moment: Vec<V3>,
    pub laws: Vec<LawCall>,
    /// Law inputs `u` (kinematic inputs then parameters, law by law).
    pub u: Vec<ExprId>,
    pub n_w: usize,
    pub n_d: usize,
    /// `(state, rate)` of internal states (friction deformation).
    pub state_rates: Vec<(usize, ExprId)>,
    /// Per element: force on its second body (reference frame) and moment
    /// about that body's c.g.
    pub element_wrench: Vec<(V3, V3)>,
    /// Per element: a contact's points (none for other elements), for its `slip` output.
    pub contact_points: Vec<Vec<PointSlip>>,
    /// Per element: where a runtime law's outputs start in `w`, for its fields.
    pub law_outputs: Vec<Option<usize>>,
    /// Every term of the net forces and moments: `(element, body, force,
    /// moment)`, so that the Jacobian can differentiate each element's
    /// share alone.
    pub contributions: Vec<(usize, usize, V3, V3)>,
}

/// What a contact point's slip speed is computed from.
#[derive(Clone, Copy)]
pub(crate) struct PointSlip {
    normal_force: ExprId,
    /// Velocity of the point relative to the plane, tangent basis.
    sliding: [ExprId; 2],
    /// Rate of the friction deformation `z`.
    z_rate: [ExprId; 2],
}

impl PointSlip {
    /// `|v_t - dz/dt|`, the velocity of the friction law's slider, while the
    /// point is in contact; 0 out of contact (where `z` follows `v_t`
    /// unloaded and no force slides).
    fn speed(&self, g: &mut crate::expr::Graph) -> ExprId {
        let wx = g.sub(self.sliding[0], self.z_rate[0]);
        let wy = g.sub(self.sliding[1], self.z_rate[1]);
        let wx2 = g.mul(wx, wx);
        let wy2 = g.mul(wy, wy);
        let w2 = g.add(wx2, wy2);
        let w = g.sqrt(w2);
        let zero = g.constant(0.0);
        g.select(self.normal_force, w, zero)
    }
}

impl Forces {
    pub fn new(
        cx: &mut Ctx,
        layout: &mut StateLayout,
        bodies: &[BodyKin],
    ) -> Result<Forces, CompileError> {
        let nb = bodies.len();
        let zero = vec3::zero(&mut cx.g);
        let mut fs = Forces {
            force: vec![zero; nb],
            moment: vec![zero; nb],
            laws: Vec::new(),
            u: Vec::new(),
            n_w: 0,
            n_d: 0,
            state_rates: Vec::new(),
            element_wrench: Vec::new(),
            contact_points: Vec::new(),
            law_outputs: Vec::new(),
            contributions: Vec::new(),
        };
        let model = cx.model;
        for el in &model.elements {
            let mut points = Vec::new();
            let mut law_outputs = None;
            let wrench = match &el.kind {
                ElementKind::Spring(s) => fs.spring(cx, bodies, s),
                ElementKind::PointPlane(c) => {
                    fs.point_plane(cx, layout, bodies, &el.name, c, &mut points)
                }
                ElementKind::Generic(gen) => {
                    law_outputs = Some(fs.n_w);
                    fs.generic(cx, bodies, &el.name, gen)?
                }
            };
            fs.law_outputs.push(law_outputs);
            fs.element_wrench.push(wrench);
            fs.contact_points.push(points);
        }
        Ok(fs)
    }

    /// Apply force `f` at point `p` to `body` (reference frame).
    fn apply(&mut self, cx: &mut Ctx, bodies: &[BodyKin], body: usize, p: V3, f: V3) {
        let r = vec3::sub(&mut cx.g, p, bodies[body].cg);
        let m = vec3::cross(&mut cx.g, r, f);
        self.force[body] = vec3::add(&mut cx.g, self.force[body], f);
        self.moment[body] = vec3::add(&mut cx.g, self.moment[body], m);
        let element = self.element_wrench.len();
        self.contributions.push((element, body, f, m));
    }

    fn apply_moment(&mut self, cx: &mut Ctx, body: usize, m: V3) {
        self.moment[body] = vec3::add(&mut cx.g, self.moment[body], m);
        let element = self.element_wrench.len();
        let zero = vec3::zero(&mut cx.g);
        self.contributions.push((element, body, zero, m));
    }

    /// A wrench (force at `p`, moment) on `b`, the opposite on `a`; returns
    /// the wrench on `b` with the moment about `b`'s c.g.
    fn apply_pair(
        &mut self,
        cx: &mut Ctx,
        bodies: &[BodyKin],
        a: usize,
        b: usize,
        p: V3,
        f: V3,
        m: V3,
    ) -> (V3, V3) {
        self.apply(cx, bodies, b, p, f);
        self.apply_moment(cx, b, m);
        let (nf, nm) = (vec3::neg(&mut cx.g, f), vec3::neg(&mut cx.g, m));
        self.apply(cx, bodies, a, p, nf);
        self.apply_moment(cx, a, nm);
        let r = vec3::sub(&mut cx.g, p, bodies[b].cg);
        let about_cg = vec3::cross(&mut cx.g, r, f);
        (f, vec3::add(&mut cx.g, about_cg, m))
    }

    /// Relative position and velocity of `b`'s origin in `a`'s axes.
    fn relative(cx: &mut Ctx, fa: &FrameKin, fb: &FrameKin) -> (V3, V3) {
        let delta = vec3::sub(&mut cx.g, fb.origin, fa.origin);
        let d = vec3::mat_t_vec(&mut cx.g, &fa.axes, delta);
        let dv = vec3::sub(&mut cx.g, fb.origin_velocity, fa.origin_velocity);
        let transport = vec3::cross(&mut cx.g, fa.omega, delta);
        let dv = vec3::sub(&mut cx.g, dv, transport);
        let ddot = vec3::mat_t_vec(&mut cx.g, &fa.axes, dv);
        (d, ddot)
    }

    fn spring(&mut self, cx: &mut Ctx, bodies: &[BodyKin], s: &Spring) -> (V3, V3) {
        let fa = frame(cx, bodies, s.a);
        let fb = frame(cx, bodies, s.b);
        let (d, ddot) = Self::relative(cx, &fa, &fb);
        // Small rotation of b relative to a: the skew part of R_a^T R_b.
        let r = vec3::mat_t_mul(&mut cx.g, &fa.axes, &fb.axes);
        let half = cx.g.constant(0.5);
        let skew = |cx: &mut Ctx, i: usize, j: usize| {
            let x = cx.g.sub(r[i][j], r[j][i]);
            cx.g.mul(half, x)
        };
        let theta = [skew(cx, 2, 1), skew(cx, 0, 2), skew(cx, 1, 0)];
        let dw = vec3::sub(&mut cx.g, fb.omega, fa.omega);
        let theta_dot = vec3::mat_t_vec(&mut cx.g, &fa.axes, dw);
        let deform = [d[0], d[1], d[2], theta[0], theta[1], theta[2]];
        let rate = [
            ddot[0],
            ddot[1],
            ddot[2],
            theta_dot[0],
            theta_dot[1],
            theta_dot[2],
        ];
        let mut w = [deform[0]; 6];
        for k in 0..6 {
            let kk = cx.expr(&s.stiffness[k]);
            let c = cx.expr(&s.damping[k]);
            let pre = cx.expr(&s.preload[k]);
            let elastic = cx.g.mul(kk, deform[k]);
            let viscous = cx.g.mul(c, rate[k]);
            let x = cx.g.sub(pre, elastic);
            w[k] = cx.g.sub(x, viscous);
        }
        let f = vec3::mat_vec(&mut cx.g, &fa.axes, [w[0], w[1], w[2]]);
        let m = vec3::mat_vec(&mut cx.g, &fa.axes, [w[3], w[4], w[5]]);
        self.apply_pair(cx, bodies, fa.body, fb.body, fb.origin, f, m)
    }

    /// Reserve a law call's slots; returns (u offset, w offset, d offset).
    fn push_law(
        &mut self,
        kind: LawKind,
        name: String,
        kinematic: Vec<ExprId>,
        params: Vec<ExprId>,
        n_outputs: usize,
    ) -> usize {
        let u_offset = self.u.len();
        let (n_kinematic, n_params) = (kinematic.len(), params.len());
        self.u.extend(kinematic);
        self.u.extend(params);
        let w_offset = self.n_w;
        self.n_w += n_outputs;
        self.laws.push(LawCall {
            kind,
            name,
            u_offset,
            n_kinematic,
            n_params,
            w_offset,
            n_outputs,
            d_offset: self.n_d,
            deformation_states: None,
        });
        self.n_d += n_outputs * n_kinematic;
        w_offset
    }

    fn point_plane(
        &mut self,
        cx: &mut Ctx,
        layout: &mut StateLayout,
        bodies: &[BodyKin],
        name: &str,
        c: &PointPlane,
        points: &mut Vec<PointSlip>,
    ) -> (V3, V3) {
        let plane = frame(cx, bodies, c.plane);
        let n = vec3::column(&plane.axes, 2);
        let t1 = vec3::column(&plane.axes, 0);
        let t2 = vec3::column(&plane.axes, 1);
        let n_dot = vec3::cross(&mut cx.g, plane.omega, n);
        let clearance = cx.expr(&c.clearance);
        let written = |name: &str| {
            c.law
                .iter()
                .find(|(k, _)| k == name)
                .map(|(_, e)| e.clone())
        };
        let params: Vec<ExprId> = CONTACT_LAW_PARAMS
            .iter()
            .map(|(pname, _)| {
                let e = match (*pname, written(pname)) {
                    (_, Some(e)) => e,
                    ("z_stick", None) => Expr::Const(STICK_DEFORMATION),
                    // The stick damper takes the normal element's time constant.
                    ("tau_t", None) => match (written("cc"), written("kc")) {
                        (Some(cc), Some(kc)) => Expr::div(cc, kc),
                        _ => Expr::Const(f64::NAN),
                    },
                    // The DSL fills Table 2.3's parameters (preset or written);
                    // a missing one would be a DSL bug, and NaN stops the solver.
                    _ => Expr::Const(f64::NAN),
                };
                cx.expr(&e)
            })
            .collect();
        let zero = vec3::zero(&mut cx.g);
        let (mut total_f, mut total_m) = (zero, zero);
        for (pi, pref) in c.points.iter().enumerate() {
            let pf = frame(cx, bodies, *pref);
            let marker_name = pref
                .marker
                .map(|m| cx.model.bodies[pref.body].markers[m].name.clone())
                .unwrap_or_else(|| format!("p{pi}"));
            let point_name = format!("{name}.{marker_name}");
            let rel = vec3::sub(&mut cx.g, pf.origin, plane.origin);
            let height = vec3::dot(&mut cx.g, n, rel);
            let pen = cx.g.neg(height);
            let pen = cx.g.sub(pen, clearance);
            let dv = vec3::sub(&mut cx.g, pf.origin_velocity, plane.origin_velocity);
            let a = vec3::dot(&mut cx.g, n_dot, rel);
            let b = vec3::dot(&mut cx.g, n, dv);
            let h_rate = cx.g.add(a, b);
            let pen_rate = cx.g.neg(h_rate);
            // The plane moves with its frame: for an unspun marker (an axle
            // box on a wheelset) that excludes the body's spin.
            let carried = vec3::cross(&mut cx.g, plane.omega, rel);
            let va = vec3::add(&mut cx.g, plane.origin_velocity, carried);
            let slip = vec3::sub(&mut cx.g, pf.origin_velocity, va);
            let s1 = vec3::dot(&mut cx.g, t1, slip);
            let s2 = vec3::dot(&mut cx.g, t2, slip);
            let z1 = layout.push_internal(format!("{point_name}.zx"));
            let z2 = layout.push_internal(format!("{point_name}.zy"));
            let (y1, y2) = (cx.y(z1), cx.y(z2));
            let w = self.push_law(
                LawKind::PointPlane,
                point_name,
                vec![pen, pen_rate, s1, s2, y1, y2],
                params.clone(),
                POINT_PLANE_OUTPUTS,
            );
            if let Some(law) = self.laws.last_mut() {
                law.deformation_states = Some([z1, z2]);
            }
            debug_assert_eq!(POINT_PLANE_KINEMATIC_INPUTS, 6);
            let out: Vec<ExprId> = (0..POINT_PLANE_OUTPUTS)
                .map(|k| cx.g.input(ARG_W, w + k))
                .collect();
            let fn_ = vec3::scale(&mut cx.g, out[0], n);
            let f1 = vec3::scale(&mut cx.g, out[1], t1);
            let f2 = vec3::scale(&mut cx.g, out[2], t2);
            let f = vec3::add(&mut cx.g, fn_, f1);
            let f = vec3::add(&mut cx.g, f, f2);
            self.state_rates.push((z1, out[3]));
            self.state_rates.push((z2, out[4]));
            points.push(PointSlip {
                normal_force: out[0],
                sliding: [s1, s2],
                z_rate: [out[3], out[4]],
            });
            let (fb, mb) = self.apply_pair(cx, bodies, plane.body, pf.body, pf.origin, f, zero);
            total_f = vec3::add(&mut cx.g, total_f, fb);
            total_m = vec3::add(&mut cx.g, total_m, mb);
        }
        (total_f, total_m)
    }

    fn generic(
        &mut self,
        cx: &mut Ctx,
        bodies: &[BodyKin],
        name: &str,
        gen: &Generic,
    ) -> Result<(V3, V3), CompileError> {
        let Some(kind) = LawKind::generic_law(&gen.law) else {
            let laws: Vec<&str> = LawKind::ELEMENT_LAWS.iter().map(|k| k.name()).collect();
            return Err(CompileError(format!(
                "element `{name}`: unknown law `{}`; the runtime provides: {}",
                gen.law,
                laws.join(", ")
            )));
        };
        let wanted = kind.parameters();
        if gen.params.len() != wanted.len() {
            let names: Vec<&str> = wanted.iter().map(|(n, _)| *n).collect();
            return Err(CompileError(format!(
                "element `{name}`: the law `{}` takes {} parameters ({}), not {}",
                gen.law,
                wanted.len(),
                names.join(", "),
                gen.params.len()
            )));
        }
        let fa = frame(cx, bodies, gen.a);
        let fb = frame(cx, bodies, gen.b);
        let (d, ddot) = Self::relative(cx, &fa, &fb);
        // Cardan angles z-x-y of b in a: R = Rz(psi) Rx(phi) Ry(theta).
        let r = vec3::mat_t_mul(&mut cx.g, &fa.axes, &fb.axes);
        let psi = {
            let s = cx.g.neg(r[0][1]);
            cx.g.atan2(s, r[1][1])
        };
        let phi = {
            let a = cx.g.mul(r[0][1], r[0][1]);
            let b = cx.g.mul(r[1][1], r[1][1]);
            let c = cx.g.add(a, b);
            let c = cx.g.sqrt(c);
            cx.g.atan2(r[2][1], c)
        };
        let theta = {
            let s = cx.g.neg(r[2][0]);
            cx.g.atan2(s, r[2][2])
        };
        // Angular velocity of b's body (with its spin), relative to a.
        let dw = vec3::sub(&mut cx.g, bodies[fb.body].omega, fa.omega);
        let w_rel = vec3::mat_t_vec(&mut cx.g, &fa.axes, dw);
        let kinematic = vec![
            d[0], d[1], d[2], phi, theta, psi, ddot[0], ddot[1], ddot[2], w_rel[0], w_rel[1],
            w_rel[2],
        ];
        debug_assert_eq!(kinematic.len(), ELEMENT_KINEMATIC_INPUTS);
        let mut params: Vec<ExprId> = gen.params.iter().map(|p| cx.expr(p)).collect();
        params.push(cx.time);
        let w = self.push_law(kind, name.to_string(), kinematic, params, kind.outputs());
        let out: Vec<ExprId> = (0..ELEMENT_OUTPUTS)
            .map(|k| cx.g.input(ARG_W, w + k))
            .collect();
        let f = vec3::mat_vec(&mut cx.g, &fa.axes, [out[0], out[1], out[2]]);
        let m = vec3::mat_vec(&mut cx.g, &fa.axes, [out[3], out[4], out[5]]);
        Ok(self.apply_pair(cx, bodies, fa.body, fb.body, fb.origin, f, m))
    }
}

/// Named outputs: names, SI units, expressions of `(t, y, p, w)`.
pub(crate) fn outputs(
    cx: &mut Ctx,
    layout: &StateLayout,
    bodies: &[BodyKin],
    forces: &mut Forces,
) -> (Vec<String>, Vec<String>, Vec<ExprId>) {
    let model = cx.model;
    let mut names = Vec::new();
    let mut units = Vec::new();
    let mut exprs = Vec::new();
    for o in &model.outputs {
        let wrench = &forces.element_wrench;
        let points = &forces.contact_points;
        let law_outputs = &forces.law_outputs;
        let mut resolve = |g: &mut crate::expr::Graph, e: &Expr| -> Option<ExprId> {
            match e {
                Expr::Coord(b, c) => {
                    let bk = &bodies[*b];
                    Some(match (layout.body_offset[*b], c) {
                        (_, Coord::Joint(k)) => match layout.joint_offset[*b] {
                            Some(o) => g.input(super::ARG_Y, o + k),
                            // The DSL offers joint fields only on jointed bodies.
                            None => g.constant(f64::NAN),
                        },
                        (Some(off), Coord::Position(k)) => g.input(super::ARG_Y, off + k),
                        (Some(off), Coord::Angle(k)) => g.input(super::ARG_Y, off + 3 + k),
                        (Some(off), Coord::Velocity(k)) => g.input(super::ARG_Y, off + 6 + k),
                        (Some(off), Coord::AngularVelocity(k)) => {
                            g.input(super::ARG_Y, off + 9 + k)
                        }
                        (None, Coord::Position(k)) => bk.cg[*k],
                        (None, Coord::Velocity(k)) => bk.velocity[*k],
                        (None, Coord::AngularVelocity(k)) => bk.omega_body[*k],
                        // Angles of fixed and prescribed bodies: small-angle
                        // rotation vector of their orientation.
                        (None, Coord::Angle(k)) => {
                            let (i, j) = ((*k + 1) % 3, (*k + 2) % 3);
                            let x = g.sub(bk.rot[j][i], bk.rot[i][j]);
                            let h = g.constant(0.5);
                            g.mul(h, x)
                        }
                    })
                }
                Expr::ElementForce(el, k) => {
                    let (f, m) = wrench[*el];
                    Some(if *k < 3 { f[*k] } else { m[*k - 3] })
                }
                // The DSL offers law fields only on elements whose law has them.
                Expr::LawField(el, k) => Some(match law_outputs[*el] {
                    Some(w) => g.input(super::ARG_W, w + ELEMENT_OUTPUTS + k),
                    None => g.constant(f64::NAN),
                }),
                // The DSL offers `slip` only on contacts, which have points.
                Expr::ContactSlip(el) => {
                    let speeds: Vec<ExprId> = points[*el].iter().map(|p| p.speed(g)).collect();
                    Some(
                        speeds
                            .into_iter()
                            .reduce(|a, b| g.max(a, b))
                            .unwrap_or_else(|| g.constant(f64::NAN)),
                    )
                }
                _ => None,
            }
        };
        let e = cx.expr_with(&o.value, &mut resolve);
        names.push(o.name.clone());
        units.push(o.unit.clone());
        exprs.push(e);
    }
    (names, units, exprs)
}
