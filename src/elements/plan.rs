//! The elements' right-hand-side forces $D - \partial V_{el}/\partial q - C\dot q$ in closed
//! forms, compiled once per element ([`ForcePlan`]).
//!
//! [`Element::add_forces`] evaluates an element on its own: world positions of its points from
//! the frame placements, then its gradient row from the motion subspaces (`measure.rs`). Two
//! kinds of element have an exact form that needs much less, and the equations of motion
//! evaluate them that way; every other element (and every other quantity: potential,
//! rigidity, damping matrices, the forces of one element) goes through [`Element`].
//!
//! **A distance across one revolute joint.** The distance of two points depends only on the
//! coordinates of the joints between their frames (`measure.rs`). When that is one revolute
//! coordinate $k$ (a cylinder between the two bodies its joint connects, a spring across a
//! hinge), write both points in the frame of the shallower point $a$: the deeper point is
//! $P\,R(q_k)\,b + t$, with $b$ its position in the joint's frame, $(P, t)$ the fixed placement
//! of the joint frame before its rotation and $R = I + s E + (1 - c) E^2$ the kinematics'
//! rotation about the axis $e$ ($E x = e \times x$; $c, s = \cos q_k, \sin q_k$). So
//!
//! $$ d(q_k) = P R(q_k) b + t - a = w + c\,u + s\,v,\qquad
//!    w = P\bigl(b + e \times (e \times b)\bigr) + t - a,\quad
//!    u = -P\,e \times (e \times b),\quad v = P\,e \times b, $$
//!
//! and
//!
//! $$ l = \lvert d \rvert,\qquad \frac{\partial l}{\partial q_k} = \frac{d \cdot (c\,v - s\,u)}{l},
//!    \qquad \dot l = \frac{\partial l}{\partial q_k}\,\dot q_k: $$
//!
//! three constant vectors and the joint's sine and cosine from the kinematic pass, no frame
//! placement. (For a unit axis $\lvert d\rvert^2 = \alpha + \beta\cos q_k + \gamma \sin q_k$,
//! the law of cosines by which the excavator literature writes its cylinder lengths.) The
//! force acts on coordinate $k$ alone: $f_k \mathrel{-}= (k_e (l - l_0) + c_e \dot l)\,
//! \partial l / \partial q_k$.
//!
//! **Errors and edge cases are the elements'.** [`Element::add_forces`] rejects a cylinder out
//! of its stroke and two coinciding points, judged on world positions. Whenever a closed form
//! comes near either condition (thresholds widened by a bound on the two forms' rounding
//! difference, see `HingeDistance::add_forces`), gives a force that is not finite, or an
//! element evaluated on its own fails, the plan evaluates all elements one by one instead, on
//! the cold path: the result is then exactly theirs, the forces or the first failing element's
//! error in insertion order. The bound assumes placements that are rigid motions to rounding,
//! which [`SerialChain`](crate::chain::SerialChain) ensures (it normalizes axes and projects
//! offset rotations accepted within its 1e-9 tolerance).
//!
//! **The supports of one frame.** A support's height $z_i = r_3 \cdot p_i + o_z$ and its rate
//! $\dot z_i$ are affine in its point $p_i$ (frame coordinates; $r_3$ the third row of the
//! frame's rotation, $o$ its origin), and its gradient row on coordinate $j$ is
//! $\partial z_i / \partial q_j = (\omega_j \times p^w_i + v_j)_z$ with $S_j = (\omega_j, v_j)$
//! the motion subspace and $p^w_i$ the world point. So with $\mu_i = k_i (z_i - z_{0,i}) +
//! c_i \dot z_i$, $W = \sum_i \mu_i$ and $P = \sum_i \mu_i p^w_i = R \sum_i \mu_i p_i + W o$,
//!
//! $$ f_j \mathrel{-}= \sum_i \mu_i \frac{\partial z_i}{\partial q_j}
//!    = \omega_{j,x} P_y - \omega_{j,y} P_x + v_{j,z} W, $$
//!
//! one row for the whole group instead of one per support. The rate comes from the frame's
//! twist $V = \sum_{j} S_j \dot q_j = (\omega, v)$:
//! $\dot z_i = (v + \omega \times p^w_i)_z = \rho \cdot p_i + \rho_0$ with
//! $\rho = \omega_x r_2 - \omega_y r_1$, $\rho_0 = v_z + \omega_x o_y - \omega_y o_x$. As
//! $\mu_i$ is affine in $p_i$, $W$ and $\sum_i \mu_i p_i$ are sums over the group's moments,
//! formed once:
//!
//! $$ W = r_3 \cdot K_1 + K_0 o_z - Z_0 + \rho \cdot C_1 + C_0 \rho_0,\qquad
//!    \sum_i \mu_i p_i = K_2 r_3 + K_1 o_z - Z_1 + C_2 \rho + C_1 \rho_0, $$
//!
//! with the stiffness moments $K_0 = \sum k_i$, $K_1 = \sum k_i p_i$,
//! $K_2 = \sum k_i p_i p_i^\mathsf{T}$ (those that fix the paper's base block of $B$, see
//! docs/model.md), the damping moments $C_0, C_1, C_2$ alike and the preload moments
//! $Z_0 = \sum k_i z_{0,i}$, $Z_1 = \sum k_i z_{0,i} p_i$: the cost does not grow with the
//! number of supports.
//!
//! The sums run in another order than element by element, so the forces agree with
//! [`Element::add_forces`] to rounding, not bit for bit (a test checks both on random states).
//! Each height is the difference of a position and a free height of the order of the
//! frame's size, in both forms, so both carry the same absolute rounding.

use super::measure::{coincide, Measured, SpringLaw};
use super::{Attachment, Element, ElementScratch};
use crate::chain::{segments_of_frames, JointKind, MultibodyChain};
use crate::error::Result;
use crate::spatial::{Mat3, Motion, Scalar, Transform, Vec3};
use crate::workspace::Workspace;

/// The elements of a system compiled for the right-hand side (see the
/// [module documentation](self)).
#[derive(Debug, Clone, Default)]
pub(crate) struct ForcePlan {
    /// The supports, one group per frame.
    supports: Vec<SupportGroup>,
    /// The distance elements across one revolute joint.
    hinges: Vec<HingeDistance>,
    /// The indices of the elements evaluated on their own.
    others: Vec<usize>,
}

impl ForcePlan {
    /// Adds `element`, the system's element number `index`, to the plan.
    /// A system over dual numbers compiles the elements' values (its right-hand side is not
    /// evaluated; the plan is kept only so that the system has one shape for every scalar).
    pub(crate) fn add<S: Scalar, C: MultibodyChain<S> + ?Sized>(
        &mut self,
        chain: &C,
        index: usize,
        element: &Element<S>,
    ) {
        let hinge = match element {
            Element::Support(e) => {
                let Some(frame) = e.attachment().frame else {
                    // On the ground: a constant height, no force; the element says so itself.
                    self.others.push(index);
                    return;
                };
                let (point, law) = (e.attachment().values().point, e.law().values());
                match self.supports.iter_mut().find(|g| g.frame == frame) {
                    Some(g) => g.add(point, &law),
                    None => {
                        let segment = segments_of_frames(chain)[frame];
                        let mut g = SupportGroup::new(frame, segment);
                        g.add(point, &law);
                        self.supports.push(g);
                    }
                }
                return;
            }
            Element::PointSpring(e) => {
                let free = [f64::NEG_INFINITY, f64::INFINITY];
                let (a, b) = (e.a().values(), e.b().values());
                HingeDistance::compile(chain, index, a, b, e.law().values(), free)
            }
            // Through a linkage: already a function of one angle, evaluated on its own.
            Element::Cylinder(e) if e.linkage().is_some() => None,
            Element::Cylinder(e) => {
                let stroke = [e.spec().min_length().value(), e.spec().max_length().value()];
                let (a, b) = (e.a().values(), e.b().values());
                HingeDistance::compile(chain, index, a, b, e.law().values(), stroke)
            }
            Element::JointSpring(_) | Element::PointForce(_) => None,
        };
        match hinge {
            Some(h) => self.hinges.push(h),
            None => self.others.push(index),
        }
    }

    /// Re-reads the laws (stiffness, damping, free values) of `elements`, the elements the plan
    /// was compiled from, after they changed in place, in the order [`add`](Self::add) took
    /// them: the plan is then the one compiled from the changed elements, bit for bit, provided
    /// their attachments and the fixed placements between their frames are those it was
    /// compiled with. Allocates nothing.
    pub(crate) fn refresh_laws<S: Scalar>(&mut self, elements: &[Element<S>]) {
        for g in &mut self.supports {
            g.stiffness = Moments::zero();
            g.damping = Moments::zero();
            g.free = (0.0, Vec3::zeros());
        }
        for e in elements {
            if let Element::Support(e) = e {
                let at = e.attachment();
                if let Some(g) = self.supports.iter_mut().find(|g| Some(g.frame) == at.frame) {
                    g.add(at.values().point, &e.law().values());
                }
            }
        }
        for h in &mut self.hinges {
            match &elements[h.element] {
                Element::PointSpring(e) => h.law = e.law().values(),
                Element::Cylinder(e) => h.law = e.law().values(),
                _ => {}
            }
        }
    }

    /// `f = D − ∂V_el/∂q − C q̇` of all `elements` (those the plan was compiled from) at the
    /// kinematics in `ws` (placements, motion subspaces and joint sines and cosines at `q`).
    ///
    /// If a closed form comes near an element's error condition (see
    /// [`HingeDistance::add_forces`]) or an element evaluated on its own fails, the elements
    /// are evaluated one by one instead (cold path), so the result is then exactly that of
    /// [`Element::add_forces`]: the forces, or the first failing element's error.
    ///
    /// # Errors
    /// As [`Element::add_forces`], for the first failing element in insertion order.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    pub(crate) fn forces_into<C: MultibodyChain + ?Sized>(
        &self,
        elements: &[Element],
        chain: &C,
        ws: &Workspace,
        t: f64,
        q: &[f64],
        qd: &[f64],
        sc: &mut ElementScratch,
        f: &mut [f64],
    ) -> Result<()> {
        f.fill(0.0);
        let clear = self.supports.iter().all(|g| g.add_forces(ws, qd, f))
            && self.hinges.iter().all(|h| h.add_forces(ws, qd, f))
            && self
                .others
                .iter()
                .all(|&i| elements[i].add_forces(chain, ws, t, q, qd, sc, f).is_ok());
        if clear {
            Ok(())
        } else {
            one_by_one(elements, f, |e, f| e.add_forces(chain, ws, t, q, qd, sc, f))
        }
    }
}

/// `f` = the sum of `evaluate(e, f)` (which adds element `e`'s forces) over `elements` in
/// insertion order, stopping at the first error. Cold path.
#[cold]
#[inline(never)]
fn one_by_one(
    elements: &[Element],
    f: &mut [f64],
    mut evaluate: impl FnMut(&Element, &mut [f64]) -> Result<()>,
) -> Result<()> {
    f.fill(0.0);
    elements.iter().try_for_each(|e| evaluate(e, f))
}

/// A distance element whose two points are one revolute coordinate apart:
/// $d = w + c\,u + s\,v$ in the shallower point's frame.
#[derive(Debug, Clone)]
struct HingeDistance {
    /// The element's index in the system.
    element: usize,
    coordinate: usize,
    w: Vec3,
    u: Vec3,
    v: Vec3,
    /// The frame of the shallower point (`None`: the ground, the world frame).
    near_frame: Option<usize>,
    /// $E = M + T$, m: $M = \max(\lvert a\rvert, \lvert w + a\rvert + \lvert u\rvert +
    /// \lvert v\rvert)$ bounds both points' distance from the near frame's origin, $T$ is the
    /// sum of the lengths of the fixed offsets from the near frame to the far one (the
    /// intermediate origins the placements pass through).
    extent: f64,
    /// The stroke margin per metre of size, $64\,\varepsilon\,(D + 2)$ with $D$ a bound on
    /// the far frame's depth in the tree (about the compositions its placement has gone
    /// through).
    margin_per_metre: f64,
    law: SpringLaw,
    /// The cylinder's stroke $\lbrack l_{\min}, l_{\max}\rbrack$; $\lbrack -\infty, \infty\rbrack$
    /// for a spring.
    stroke: [f64; 2],
}

impl HingeDistance {
    /// The closed form of the distance from `a` to `b`, if one revolute coordinate separates
    /// their frames.
    fn compile<S: Scalar, C: MultibodyChain<S> + ?Sized>(
        chain: &C,
        element: usize,
        a: Attachment,
        b: Attachment,
        law: SpringLaw,
        stroke: [f64; 2],
    ) -> Option<Self> {
        let segment = segments_of_frames(chain);
        let seg = |at: &Attachment| at.frame.and_then(|f| segment[f]);
        // The ground sorts first (`None < Some`), as in `measure::distance`.
        let (near, far) = if seg(&b) >= seg(&a) { (a, b) } else { (b, a) };
        let coordinate = seg(&far)?;
        let joint_frame = chain.frame_of_coordinate(coordinate)?;
        let joint = chain.joint(joint_frame);
        if joint.kind != JointKind::Revolute {
            return None;
        }
        // The frames from the near point's frame (exclusive; the world for the ground) down to
        // the joint frame, and from the joint frame (exclusive) down to the far point's frame:
        // every joint on both paths but the hinge's own must be fixed.
        let pre_path = fixed_path_down(chain, near.frame, joint_frame)?;
        let far_frame = far.frame?;
        let post_path = fixed_path_down(chain, Some(joint_frame), far_frame)?;
        let (_, above) = pre_path.split_last()?;
        if above
            .iter()
            .chain(&post_path)
            .any(|&i| chain.joint(i).is_moving())
        {
            return None;
        }
        // The joint frame before its rotation, in the near point's frame: the fixed offsets.
        let compose = |path: &[usize]| {
            path.iter().fold(Transform::identity(), |t, &i| {
                t.compose(&chain.parent_t_joint(i).map(S::value))
            })
        };
        let pre = compose(&pre_path);
        // The far point in the joint's frame (after its rotation).
        let b = compose(&post_path).transform_point(far.point);
        let offsets: f64 = pre_path
            .iter()
            .chain(&post_path)
            .map(|&i| chain.parent_t_joint(i).translation.map(S::value).norm())
            .sum();
        // The number of frames above the far one (its index, in a serial chain).
        let depth = core::iter::successors(chain.parent(far_frame), |&i| chain.parent(i)).count();
        let e = joint.axis;
        let exb = e.cross(b);
        let ee_b = e.cross(exb);
        let p = |x: Vec3| pre.transform_vector(x);
        let w = pre.transform_point(b + ee_b) - near.point;
        let (u, v) = (-p(ee_b), p(exb));
        let reach = near
            .point
            .norm()
            .max((w + near.point).norm() + u.norm() + v.norm());
        Some(HingeDistance {
            element,
            coordinate,
            w,
            u,
            v,
            near_frame: near.frame,
            extent: reach + offsets,
            margin_per_metre: 64.0 * f64::EPSILON * (depth as f64 + 2.0),
            law,
            stroke,
        })
    }

    /// Adds the force to `f[k]` and returns `true`, or returns `false` (leaving `f` to be
    /// recomputed) if the length is near one of the element's error conditions, as
    /// [`Element::add_forces`] decides them from world positions: two coinciding points, a
    /// stroke limit (or a force that is not finite).
    ///
    /// Both thresholds are widened to catch every state the element could reject. With $o$
    /// the near frame's world origin, the points' world positions lie within
    /// $S = 1 + \lvert o\rvert + E$ of the world origin, so the element's squared size
    /// $1 + \lvert p_a\rvert^2 + \lvert p_b\rvert^2$ is below $2S^2$; the test here uses
    /// $4S^2$. Each form rounds the length to a few ε of the magnitudes its placements pass
    /// through (at most $S$) per composition, so the two lengths differ by far less than the
    /// margin $64\,\varepsilon (D + 2) S$ kept from the stroke limits.
    #[inline(always)]
    fn add_forces(&self, ws: &Workspace, qd: &[f64], f: &mut [f64]) -> bool {
        let k = self.coordinate;
        let (s, c) = ws.sin_cos[k];
        let d = self.w + self.u.scale(c) + self.v.scale(s);
        let l2 = d.norm_squared();
        let o = self
            .near_frame
            .map_or(0.0, |i| ws.world_t_frame[i].translation.norm());
        let size = 1.0 + o + self.extent;
        if coincide(l2, 4.0 * size * size) {
            return false;
        }
        let l = l2.sqrt();
        let margin = self.margin_per_metre * size;
        let [lo, hi] = self.stroke;
        if !(l >= lo + margin && l <= hi - margin) {
            return false;
        }
        let grad = d.dot(self.v.scale(c) - self.u.scale(s)) / l;
        let mag = self.law.magnitude(Measured {
            value: l,
            rate: grad * qd[k],
        });
        let force = mag * grad;
        f[k] -= force;
        force.is_finite()
    }
}

/// The frames on the path down from `top` (exclusive; `None`: the world) to `bottom`
/// (inclusive), top first (empty if `top` is `bottom`); `None` if `top` is not an ancestor of
/// `bottom`.
fn fixed_path_down<S: Scalar, C: MultibodyChain<S> + ?Sized>(
    chain: &C,
    top: Option<usize>,
    bottom: usize,
) -> Option<Vec<usize>> {
    let mut path = Vec::new();
    let mut at = Some(bottom);
    while at != top {
        let i = at?;
        path.push(i);
        at = chain.parent(i);
    }
    path.reverse();
    Some(path)
}

/// The supports of one frame as one elastic foundation: the stiffness and damping moments
/// of their points (frame coordinates, see the [module documentation](self)).
#[derive(Debug, Clone)]
struct SupportGroup {
    frame: usize,
    /// The segment that carries the frame (`None`: no joint moves it).
    segment: Option<usize>,
    /// $\sum k_i$, $\sum k_i p_i$, $\sum k_i p_i p_i^\mathsf{T}$.
    stiffness: Moments,
    /// $\sum c_i$, $\sum c_i p_i$, $\sum c_i p_i p_i^\mathsf{T}$.
    damping: Moments,
    /// $\sum k_i z_{0,i}$, $\sum k_i z_{0,i} p_i$: the preload moments.
    free: (f64, Vec3),
}

/// The zeroth, first and second moments $\sum w_i$, $\sum w_i p_i$, $\sum w_i p_i p_i^\mathsf{T}$
/// of weights $w_i$ at points $p_i$.
#[derive(Debug, Clone, Copy)]
struct Moments {
    sum: f64,
    first: Vec3,
    second: Mat3,
}

impl Moments {
    fn zero() -> Self {
        Moments {
            sum: 0.0,
            first: Vec3::zeros(),
            second: Mat3::zeros(),
        }
    }

    fn add(&mut self, weight: f64, p: Vec3) {
        self.sum += weight;
        self.first += p.scale(weight);
        self.second = self.second + Mat3::outer(p, p.scale(weight));
    }

    /// $\sum_i w_i (r \cdot p_i + r_0)$ and $\sum_i w_i (r \cdot p_i + r_0)\, p_i$ for an
    /// affine function $r \cdot p + r_0$ of the point.
    #[inline(always)]
    fn weigh(&self, r: Vec3, r0: f64) -> (f64, Vec3) {
        (
            r.dot(self.first) + self.sum * r0,
            self.second.mul_vec(r) + self.first.scale(r0),
        )
    }
}

impl SupportGroup {
    fn new(frame: usize, segment: Option<usize>) -> Self {
        SupportGroup {
            frame,
            segment,
            stiffness: Moments::zero(),
            damping: Moments::zero(),
            free: (0.0, Vec3::zeros()),
        }
    }

    fn add(&mut self, point: Vec3, law: &SpringLaw) {
        self.stiffness.add(law.stiffness, point);
        self.damping.add(law.damping, point);
        self.free.0 += law.stiffness * law.free;
        self.free.1 += point.scale(law.stiffness * law.free);
    }

    /// Adds the group's forces to `f`; `false` if they are not finite (the moments can
    /// overflow where the supports one by one do not: the caller then evaluates those).
    #[inline(always)]
    fn add_forces(&self, ws: &Workspace, qd: &[f64], f: &mut [f64]) -> bool {
        let m = self.segment.map_or(0, |k| k + 1);
        let (subspace, qd) = (&ws.subspace[..m], &qd[..m]);
        let moves = |k: usize| ws.moves_segment(k, self.segment);
        let placement = &ws.world_t_frame[self.frame];
        let [r1, r2, r3] = placement.rotation.m.map(Vec3::from_array);
        let o = placement.translation;
        // The frame's twist (over the coordinates that move it), then the rate of a height as
        // an affine function of the point.
        let twist = subspace
            .iter()
            .zip(qd)
            .enumerate()
            .filter(|&(k, _)| moves(k))
            .fold(Motion::zero(), |v, (_, (s, x))| v.add(s.scale(*x)));
        let (wx, wy) = (twist.ang.x, twist.ang.y);
        let rate_row = r2.scale(wx) - r1.scale(wy);
        let rate_0 = twist.lin.z + wx * o.y - wy * o.x;
        // W = Σ μ_i and Σ μ_i p_i, μ_i = k_i (z_i − z0_i) + c_i ż_i.
        let (elastic, elastic_moment) = self.stiffness.weigh(r3, o.z);
        let (damping, damping_moment) = self.damping.weigh(rate_row, rate_0);
        let total = elastic - self.free.0 + damping;
        let moment = elastic_moment - self.free.1 + damping_moment;
        // P = Σ μ_i p_i (world), its horizontal components.
        let px = r1.dot(moment) + total * o.x;
        let py = r2.dot(moment) + total * o.y;
        for (k, (fj, s)) in f[..m].iter_mut().zip(subspace).enumerate() {
            if moves(k) {
                *fj -= s.ang.x * py - s.ang.y * px + s.lin.z * total;
            }
        }
        f[..m].iter().all(|x| x.is_finite())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::machine::Machine;

    /// The default machine runs on the closed forms: its four supports (all on the
    /// undercarriage) form one group and its three cylinders are hinges (each spans one joint),
    /// so nothing is left for the one-by-one evaluation.
    #[test]
    fn bth600_compiles_to_one_support_group_and_three_hinges() {
        let ex = crate::excavator::Excavator::bth600();
        let mut plan = ForcePlan::default();
        for (i, e) in ex.system().elements().iter().enumerate() {
            plan.add(ex.chain(), i, e);
        }
        assert_eq!(plan.supports.len(), 1);
        // The paper's Σk = 6.0e7 N/m (its B₁₁), to the rounding of the derived stiffnesses.
        assert!((plan.supports[0].stiffness.sum / 6.0e7 - 1.0).abs() < 1e-12);
        let coordinates: Vec<usize> = plan.hinges.iter().map(|h| h.coordinate).collect();
        assert_eq!(coordinates, [3, 4, 5]);
        assert!(plan.others.is_empty());
    }
}
