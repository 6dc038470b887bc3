//! [`HydraulicActuator`]: a double-acting cylinder between two pins with its chamber pressures
//! as states, its friction and its end-stops.

use super::ReliefValve;
use crate::chain::MultibodyChain;
use crate::elements::measure::{coordinate, Measured, Need};
use crate::elements::mount::CylinderMount;
use crate::elements::{
    chamber_volumes_at, cylinder_areas, Attachment, CylinderSpec, ElementScratch, FourBarLinkage,
    HydraulicCylinder, JointSpring,
};
use crate::error::{check_finite, check_non_negative, check_positive, Error, Result};
use crate::workspace::Workspace;

/// Seal friction of a cylinder as a function of the extension rate $v = \dot l$: viscous plus a
/// smooth Coulomb/Stribeck term (Armstrong-Hélouvry, Dupont & Canudas de Wit, *A survey of models,
/// analysis tools and compensation methods for the control of machines with friction*,
/// Automatica 30(7), 1994: the Stribeck curve), regularised by $\tanh$ so that it is
/// smooth through $v = 0$:
///
/// $$ F_f(v) = c_v v + \bigl(F_C + (F_S - F_C)\,e^{-(v/v_S)^2}\bigr)\tanh(v/v_\varepsilon) . $$
///
/// The default is frictionless.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Friction {
    /// Viscous coefficient $c_v$, N·s/m.
    pub viscous: f64,
    /// Coulomb force $F_C$, N.
    pub coulomb: f64,
    /// Static (breakaway) force $F_S \ge F_C$, N (equal to $F_C$: no Stribeck effect).
    pub breakaway: f64,
    /// Stribeck velocity $v_S$, m/s.
    pub stribeck_velocity: f64,
    /// Regularisation velocity $v_\varepsilon$ of the $\tanh$, m/s.
    pub smoothing_velocity: f64,
}

impl Default for Friction {
    fn default() -> Self {
        Friction {
            viscous: 0.0,
            coulomb: 0.0,
            breakaway: 0.0,
            stribeck_velocity: 0.01,
            smoothing_velocity: 1e-3,
        }
    }
}

impl Friction {
    /// Viscous friction alone, $F_f = c_v v$.
    pub fn viscous(coefficient: f64) -> Self {
        Friction {
            viscous: coefficient,
            ..Friction::default()
        }
    }

    fn validate(&self, name: &str) -> Result<()> {
        check_non_negative(format_args!("{name}.friction.viscous"), self.viscous)?;
        check_non_negative(format_args!("{name}.friction.coulomb"), self.coulomb)?;
        check_non_negative(format_args!("{name}.friction.breakaway"), self.breakaway)?;
        check_positive(
            format_args!("{name}.friction.stribeck_velocity"),
            self.stribeck_velocity,
        )?;
        check_positive(
            format_args!("{name}.friction.smoothing_velocity"),
            self.smoothing_velocity,
        )?;
        if self.breakaway < self.coulomb && self.breakaway != 0.0 {
            return Err(Error::invalid(
                format!("{name}.friction.breakaway"),
                self.breakaway,
                "the breakaway force must not be below the Coulomb force (or 0: none)",
            ));
        }
        Ok(())
    }

    /// $F_f(v)$ and $dF_f/dv$.
    pub(crate) fn force(&self, v: f64) -> (f64, f64) {
        let mut f = self.viscous * v;
        let mut df = self.viscous;
        if self.coulomb > 0.0 || self.breakaway > 0.0 {
            let fs = self.breakaway.max(self.coulomb);
            let r = v / self.stribeck_velocity;
            let e = (-r * r).exp();
            let level = self.coulomb + (fs - self.coulomb) * e;
            let dlevel = (fs - self.coulomb) * e * (-2.0 * r / self.stribeck_velocity);
            let th = (v / self.smoothing_velocity).tanh();
            f += level * th;
            df += dlevel * th + level * (1.0 - th * th) / self.smoothing_velocity;
        }
        (f, df)
    }
}

/// The end-stops of the stroke: a stiff penalty contact of Hunt–Crossley form beyond either end
/// (Hunt & Crossley, *Coefficient of restitution interpreted as damping in vibroimpact*, J. Appl.
/// Mech. 42, 1975): with the penetration $\delta$ ($l_{\min} - l$ or $l - l_{\max}$, positive
/// inside the stop),
/// $F_{stop} = \max(0,\ k\delta + \lambda\,\delta\,\dot\delta)$, continuous at contact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EndStop {
    /// Contact stiffness $k$, N/m (default $10^9$: far stiffer than the oil column).
    pub stiffness: f64,
    /// Hunt–Crossley damping $\lambda$, N·s/m² (default $10^{11}$: a damping coefficient of
    /// $10^8$ N·s/m at 1 mm penetration).
    pub damping: f64,
}

impl Default for EndStop {
    fn default() -> Self {
        EndStop {
            stiffness: 1e9,
            damping: 1e11,
        }
    }
}

/// How an actuator acts on the machine: as a cylinder (between two pins, or through a four-bar
/// linkage whose $l(q_k)$ is its length; the locked cylinder's mount) or on one coordinate (a
/// rotary motor).
#[derive(Debug, Clone, PartialEq)]
enum Mount {
    Cylinder(CylinderMount),
    Coordinate(usize),
}

/// A double-acting hydraulic cylinder between two pins whose chamber pressures are states
/// (or, built by [`motor`](Self::motor), a rotary motor on one coordinate).
///
/// **Geometry** (shared with [`HydraulicCylinder`], same stroke convention): pin distance $l$,
/// $l_{\min} \le l \le l_{\max}$; piston-side (A) and rod-side (B) chambers of areas $A_A$,
/// $A_B$ and volumes
/// $V_A = V_{0A} + A_A (l - l_{\min})$, $V_B = V_{0B} + A_B (l_{\max} - l)$.
///
/// **Pressure dynamics** (the continuity equation of a compressible fluid in a control volume; Merritt, *Hydraulic
/// Control Systems*, Wiley 1967, chapter on fluid properties and flow):
///
/// $$ \dot p_A = \frac{\beta_e(p_A)}{V_A}\bigl(Q_A - A_A \dot l - Q_L\bigr),\qquad
///    \dot p_B = \frac{\beta_e(p_B)}{V_B}\bigl(Q_B + A_B \dot l + Q_L\bigr),\qquad
///    Q_L = C_L (p_A - p_B) + Q_X, $$
///
/// with the valve's flows $Q_A$, $Q_B$ into the chambers, the internal (cross-piston) leakage
/// coefficient $C_L$, the flow $Q_X$ of the cross-port relief valves if it has them
/// ([`with_port_relief`](Self::with_port_relief)), $\beta_e$ and the cavitation guard of
/// [`Fluid`](super::Fluid).
///
/// **Force on the pins** (positive: extending),
/// $F = p_A A_A - p_B A_B - F_f(\dot l) + F_{stop}$, the generalized force $F\,\nabla l$ (the
/// distance measure and its gradient of `elements/measure.rs`).
#[derive(Debug, Clone, PartialEq)]
pub struct HydraulicActuator {
    name: String,
    areas: [f64; 2],
    limits: [f64; 2],
    dead: [f64; 2],
    mount: Mount,
    leakage: f64,
    port_relief: Option<ReliefValve>,
    friction: Friction,
    end_stop: EndStop,
}

impl HydraulicActuator {
    /// The single-rod cylinder of `spec` (its `bulk_modulus` is not used: the circuit's
    /// [`Fluid`](super::Fluid) is) from pin `a` (barrel) to pin `b` (rod end); no leakage, no
    /// friction, default [`EndStop`].
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming the field: a bad `spec`, a zero dead volume (a chamber
    /// of zero volume at an end of the stroke has an infinite pressure rate), a non-finite pin.
    pub fn new(
        name: impl Into<String>,
        spec: &CylinderSpec,
        a: Attachment,
        b: Attachment,
    ) -> Result<Self> {
        let name = name.into();
        spec.validate(&name)?;
        Self::from_parts(
            name,
            cylinder_areas(spec.bore, spec.rod_diameter),
            [spec.min_length(), spec.max_length()],
            [spec.dead_volume_piston, spec.dead_volume_rod],
            a,
            b,
        )
    }

    /// A double-rod (symmetric) cylinder: both chambers of the annulus area
    /// $\pi(D^2 - d^2)/4$ of bore `bore` and rod `rod`, stroke `stroke`, pin distance fully
    /// retracted `retracted_length`, dead volumes `dead_volumes` (m³, A then B).
    ///
    /// # Errors
    /// As [`new`](Self::new).
    #[allow(clippy::too_many_arguments)]
    pub fn double_rod(
        name: impl Into<String>,
        bore: f64,
        rod: f64,
        stroke: f64,
        retracted_length: f64,
        dead_volumes: [f64; 2],
        a: Attachment,
        b: Attachment,
    ) -> Result<Self> {
        let name = name.into();
        let spec = CylinderSpec {
            bore,
            rod_diameter: rod,
            stroke,
            retracted_length,
            dead_volume_piston: dead_volumes[0],
            dead_volume_rod: dead_volumes[1],
            bulk_modulus: 1.0,
        };
        spec.validate(&name)?;
        let annulus = cylinder_areas(bore, rod)[1];
        if annulus <= 0.0 {
            return Err(Error::invalid(
                format!("{name}.rod_diameter"),
                rod,
                "the annulus area must be positive",
            ));
        }
        Self::from_parts(
            name,
            [annulus, annulus],
            [spec.min_length(), spec.max_length()],
            dead_volumes,
            a,
            b,
        )
    }

    /// The pressure-state twin of a locked cylinder: same name, geometry and pins, its viscous
    /// damping as the viscous friction.
    ///
    /// # Errors
    /// As [`new`](Self::new).
    pub fn from_cylinder(c: &HydraulicCylinder) -> Result<Self> {
        let mut a = Self::new(c.name(), c.spec(), c.a(), c.b())?;
        if let Some(l) = c.linkage() {
            a.mount = Mount::Cylinder(CylinderMount::Linkage(Box::new(l.clone())));
        }
        a.with_friction(Friction::viscous(c.damping()))
    }

    /// The single-rod cylinder of `spec` driving a body through `linkage`: its length is the
    /// linkage's $l(q_k)$ ([`FourBarLinkage`](crate::elements::FourBarLinkage)), its generalized force $F\,l'(q_k)$ on the
    /// driven joint alone. Otherwise as [`new`](Self::new); [`a`](Self::a) is the barrel pin,
    /// [`b`](Self::b) the connecting link's pin on the driven body.
    ///
    /// # Errors
    /// As [`new`](Self::new).
    pub fn with_linkage(
        name: impl Into<String>,
        spec: &CylinderSpec,
        linkage: FourBarLinkage,
    ) -> Result<Self> {
        let mut a = Self::new(
            name,
            spec,
            linkage.base_attachment(),
            linkage.driven_attachment(),
        )?;
        a.mount = Mount::Cylinder(CylinderMount::Linkage(Box::new(linkage)));
        Ok(a)
    }

    /// A fixed-displacement hydraulic motor of displacement `displacement` $D_m$ (m³ per
    /// revolution) turning coordinate `coordinate` (rad; through a gear of ratio $i$, pass
    /// $i D_m$), with the constant chamber volumes `volumes` $[V_A, V_B]$ (m³: the motor's
    /// inner volume and the lines, each > 0). Flow into A turns it positively.
    ///
    /// It is the same element as a cylinder with the coordinate $\psi$ as its measure $l$ and
    /// both areas equal to the displacement per radian $D_m/(2\pi)$: the chamber equations
    /// $\dot p_A = \beta_e/V_A\,(Q_A - D_m\dot\psi/(2\pi) - Q_L)$,
    /// $\dot p_B = \beta_e/V_B\,(Q_B + D_m\dot\psi/(2\pi) + Q_L)$ and the torque
    /// $M = D_m (p_A - p_B)/(2\pi) - M_f(\dot\psi)$ of the ideal motor (Merritt, *Hydraulic
    /// Control Systems*, Wiley 1967, §5.5 hydraulic motors; Jelali & Kroll, *Hydraulic
    /// Servo-systems*, Springer 2003, eq. 3.40: $M = D_m\Delta p/(2\pi)$ with $D_m$ per
    /// revolution). The [`Friction`] is then in N·m and N·m·s/rad; no end-stops (a slew turns
    /// freely); the leakage $C_L$ is the motor's cross-port leakage.
    ///
    /// ```
    /// use excavator_dynamics::hydraulics::HydraulicActuator;
    /// // 2 L/rev, 1 L in each chamber with its line, on coordinate 3.
    /// let m = HydraulicActuator::motor("swing_motor", 3, 2e-3, [1e-3, 1e-3])?;
    /// assert_eq!(m.coordinate(), Some(3));
    /// assert!((m.areas()[0] - 2e-3 / std::f64::consts::TAU).abs() < 1e-18);
    /// assert!(HydraulicActuator::motor("m", 3, -1.0, [1e-3, 1e-3]).is_err());
    /// # Ok::<(), excavator_dynamics::Error>(())
    /// ```
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming the field for a non-positive or non-finite
    /// displacement or volume.
    pub fn motor(
        name: impl Into<String>,
        coordinate: usize,
        displacement: f64,
        volumes: [f64; 2],
    ) -> Result<Self> {
        let name = name.into();
        check_positive(format_args!("{name}.displacement"), displacement)?;
        let a = displacement / core::f64::consts::TAU;
        let mut m = Self::from_parts(
            name,
            [a, a],
            [f64::NEG_INFINITY, f64::INFINITY],
            volumes,
            Attachment::ground(crate::spatial::Vec3::zeros()),
            Attachment::ground(crate::spatial::Vec3::zeros()),
        )?;
        m.mount = Mount::Coordinate(coordinate);
        Ok(m)
    }
    /// The locked twin of a [`motor`](Self::motor): a [`JointSpring`] of the same name on its
    /// coordinate, relaxed at `rest`, of the oil-column stiffness
    /// $\kappa = \beta\,(A_A^2/V_A + A_B^2/V_B)$ with the bulk modulus `bulk_modulus` (the
    /// torsional analogue of the locked cylinder's $k$), damped by the viscous friction.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a cylinder (it has pins: see
    /// [`HydraulicCylinder`]), a non-positive bulk modulus or a non-finite `rest`.
    pub fn locked_joint_spring(&self, bulk_modulus: f64, rest: f64) -> Result<JointSpring> {
        check_positive(format_args!("{}.bulk_modulus", self.name), bulk_modulus)?;
        let Some(k) = self.coordinate() else {
            return Err(Error::invalid(
                format!("{}.coordinate", self.name),
                f64::NAN,
                "only a motor has a locked joint spring; a cylinder's twin is a HydraulicCylinder",
            ));
        };
        let [aa, ab] = self.areas;
        let [va, vb] = self.dead;
        let stiffness = bulk_modulus * (aa * aa / va + ab * ab / vb);
        JointSpring::new(self.name.clone(), k, stiffness, rest)?.with_damping(self.friction.viscous)
    }
    fn from_parts(
        name: String,
        areas: [f64; 2],
        limits: [f64; 2],
        dead: [f64; 2],
        a: Attachment,
        b: Attachment,
    ) -> Result<Self> {
        check_positive(format_args!("{name}.piston_area"), areas[0])?;
        check_positive(format_args!("{name}.rod_side_area"), areas[1])?;
        check_positive(format_args!("{name}.dead_volume_piston"), dead[0])?;
        check_positive(format_args!("{name}.dead_volume_rod"), dead[1])?;
        for v in a.point.to_array().into_iter().chain(b.point.to_array()) {
            check_finite(format_args!("{name}.pin"), v)?;
        }
        Ok(HydraulicActuator {
            name,
            areas,
            limits,
            dead,
            mount: Mount::Cylinder(CylinderMount::Pins(a, b)),
            leakage: 0.0,
            port_relief: None,
            friction: Friction::default(),
            end_stop: EndStop::default(),
        })
    }

    /// The same actuator with the internal leakage coefficient $C_L$ (m³/(s·Pa), ≥ 0).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a negative or non-finite value.
    pub fn with_leakage(mut self, coefficient: f64) -> Result<Self> {
        check_non_negative(format_args!("{}.leakage", self.name), coefficient)?;
        self.leakage = coefficient;
        Ok(self)
    }

    /// The same actuator with a pair of cross-port relief valves of characteristic `relief`
    /// between its chambers (a swing motor's "swing relief" or "shock" valves; a cylinder's
    /// port relief): each opens when its chamber's pressure exceeds the other's by the cracking
    /// pressure $p_c$ and returns the oil to the other chamber, the low-pressure side
    /// (Caterpillar, *312F and 313F Excavator Systems Operation*, "Relief Valve (Swing)";
    /// Hyundai, *R35Z-7 Service Manual*, §2 swing device, "Relief valve": "installed in the
    /// main port A and B lines … the relief valve return oil to the counterpart main low
    /// pressure line"). With $\Delta p = p_A - p_B$ the flow from A to B is
    ///
    /// $$ Q_X = Q_r(\Delta p) - Q_r(-\Delta p) $$
    ///
    /// ([`ReliefValve::flow`]: smooth, so the Jacobian stays finite), added to the internal
    /// leakage $Q_L$ in the chamber equations; its power $Q_X \Delta p \ge 0$ is a loss. No
    /// anti-cavitation (make-up) check valves: the cavitation guard of the
    /// [`Fluid`](super::Fluid) holds the low side.
    ///
    /// ```
    /// use excavator_dynamics::excavator::SLEW;
    /// use excavator_dynamics::hydraulics::{HydraulicActuator, ReliefValve};
    /// let relief = ReliefValve { cracking_pressure: 280e5, gain: 1e-9, width: 5e5 };
    /// let m = HydraulicActuator::motor("swing_motor", SLEW, 5e-3, [1e-3, 1e-3])?
    ///     .with_port_relief(relief)?;
    /// assert_eq!(m.port_relief(), Some(relief));
    /// assert_eq!(m.internal_flow(200e5, 1e5), 0.0); // below the setting: shut
    /// assert!(m.internal_flow(300e5, 1e5) > 0.0); // A relieves into B
    /// assert_eq!(m.internal_flow(1e5, 300e5), -m.internal_flow(300e5, 1e5));
    /// # Ok::<(), excavator_dynamics::Error>(())
    /// ```
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `<name>.port_relief.<field>`.
    pub fn with_port_relief(mut self, relief: ReliefValve) -> Result<Self> {
        relief.validate(&format!("{}.port_relief", self.name))?;
        self.port_relief = Some(relief);
        Ok(self)
    }

    /// The cross-port relief valves, if any ([`with_port_relief`](Self::with_port_relief)).
    pub fn port_relief(&self) -> Option<ReliefValve> {
        self.port_relief
    }

    /// The flow from chamber A to chamber B inside the actuator at the chamber pressures
    /// `pa`, `pb` (m³/s): the leakage $C_L(p_A - p_B)$ plus the cross-port relief flow $Q_X$.
    pub fn internal_flow(&self, pa: f64, pb: f64) -> f64 {
        self.internal_flow_and_slope(pa, pb).0
    }

    /// [`internal_flow`](Self::internal_flow) and its slope in $p_A - p_B$.
    #[inline]
    pub(crate) fn internal_flow_and_slope(&self, pa: f64, pb: f64) -> (f64, f64) {
        let dp = pa - pb;
        let (mut q, mut dq) = (self.leakage * dp, self.leakage);
        if let Some(r) = &self.port_relief {
            let (qa, da) = r.flow(dp);
            let (qb, db) = r.flow(-dp);
            q += qa - qb;
            dq += da + db;
        }
        (q, dq)
    }

    /// The same actuator with the seal friction `friction`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming the bad field.
    pub fn with_friction(mut self, friction: Friction) -> Result<Self> {
        friction.validate(&self.name)?;
        self.friction = friction;
        Ok(self)
    }

    /// The same actuator with the end-stops `end_stop`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a non-positive stiffness or a negative damping.
    pub fn with_end_stop(mut self, end_stop: EndStop) -> Result<Self> {
        check_positive(
            format_args!("{}.end_stop.stiffness", self.name),
            end_stop.stiffness,
        )?;
        check_non_negative(
            format_args!("{}.end_stop.damping", self.name),
            end_stop.damping,
        )?;
        self.end_stop = end_stop;
        Ok(self)
    }

    /// The same actuator with the dead volumes $V_{0A}$, $V_{0B}$ (m³, > 0).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a non-positive or non-finite volume.
    pub fn with_dead_volumes(mut self, dead: [f64; 2]) -> Result<Self> {
        check_positive(format_args!("{}.dead_volume_piston", self.name), dead[0])?;
        check_positive(format_args!("{}.dead_volume_rod", self.name), dead[1])?;
        self.dead = dead;
        Ok(self)
    }

    /// The actuator's name.
    pub fn name(&self) -> &str {
        &self.name
    }
    /// The areas $[A_A, A_B]$, m².
    pub fn areas(&self) -> [f64; 2] {
        self.areas
    }
    /// The stroke limits $[l_{\min}, l_{\max}]$ of the pin distance, m.
    pub fn limits(&self) -> [f64; 2] {
        self.limits
    }
    /// The dead volumes $[V_{0A}, V_{0B}]$, m³.
    pub fn dead_volumes(&self) -> [f64; 2] {
        self.dead
    }
    /// Barrel pin (a [`motor`](Self::motor) has none: the world origin).
    pub fn a(&self) -> Attachment {
        match &self.mount {
            Mount::Cylinder(m) => m.a(),
            Mount::Coordinate(_) => Attachment::ground(crate::spatial::Vec3::zeros()),
        }
    }
    /// Rod-end pin (a [`motor`](Self::motor) has none: the world origin; through a
    /// [linkage](Self::with_linkage): the connecting link's pin on the driven body).
    pub fn b(&self) -> Attachment {
        match &self.mount {
            Mount::Cylinder(m) => m.b(),
            Mount::Coordinate(_) => Attachment::ground(crate::spatial::Vec3::zeros()),
        }
    }
    /// The linkage it drives, if it acts [through one](Self::with_linkage).
    pub fn linkage(&self) -> Option<&FourBarLinkage> {
        match &self.mount {
            Mount::Cylinder(m) => m.linkage(),
            Mount::Coordinate(_) => None,
        }
    }
    /// The coordinate a [`motor`](Self::motor) turns (`None` for a cylinder).
    pub fn coordinate(&self) -> Option<usize> {
        match self.mount {
            Mount::Cylinder(_) => None,
            Mount::Coordinate(k) => Some(k),
        }
    }
    /// Internal leakage coefficient $C_L$, m³/(s·Pa).
    pub fn leakage(&self) -> f64 {
        self.leakage
    }
    /// The seal friction.
    pub fn friction(&self) -> Friction {
        self.friction
    }
    /// The end-stops.
    pub fn end_stop(&self) -> EndStop {
        self.end_stop
    }

    /// The chamber volumes $[V_A, V_B]$ at pin distance `length` (m³; not checked: they turn
    /// negative only far inside an end-stop). A [`motor`](Self::motor)'s are its constant
    /// volumes, whatever the angle.
    pub fn chamber_volumes(&self, length: f64) -> [f64; 2] {
        match self.mount {
            Mount::Cylinder(_) => chamber_volumes_at(self.areas, self.limits, self.dead, length),
            Mount::Coordinate(_) => self.dead,
        }
    }
    /// The actuator's measure $l$ (pin distance, or a motor's coordinate), its rate and its
    /// gradient into `sc` (what `need` asks), at the kinematics of `ws` and coordinates `q`.
    ///
    /// # Errors
    /// Those of the distance of the pins (coinciding pins).
    #[inline(always)]
    pub(crate) fn measure<C: MultibodyChain + ?Sized>(
        &self,
        chain: &C,
        ws: &Workspace,
        q: &[f64],
        sc: &mut ElementScratch,
        need: Need<'_>,
    ) -> Result<Measured> {
        match &self.mount {
            Mount::Cylinder(m) => m.measure(&self.name, chain, ws, q, sc, need),
            Mount::Coordinate(k) => Ok(coordinate(q, *k, sc, need)),
        }
    }

    /// The actuator's measure $l$ alone at the kinematics of `ws` (pose `q`).
    ///
    /// # Errors
    /// A linkage that cannot be assembled at `q`.
    pub(crate) fn length(&self, ws: &Workspace, q: &[f64]) -> Result<f64> {
        match &self.mount {
            Mount::Cylinder(m) => m.length(ws, q),
            Mount::Coordinate(k) => Ok(q[*k]),
        }
    }
    /// Checks the mount against `chain`: pins on its frames, a motor's coordinate in range.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming the pin or `<name>.coordinate`.
    pub(crate) fn check<C: MultibodyChain + ?Sized>(&self, chain: &C) -> Result<()> {
        match &self.mount {
            Mount::Cylinder(m) => m.check(&self.name, chain),
            Mount::Coordinate(k) if *k < chain.dof() => Ok(()),
            Mount::Coordinate(k) => Err(Error::invalid(
                format!("{}.coordinate", self.name),
                *k as f64,
                "coordinate index out of range for the chain",
            )),
        }
    }

    /// The pressure force $p_A A_A - p_B A_B$, N.
    pub fn pressure_force(&self, pressures: [f64; 2]) -> f64 {
        pressures[0] * self.areas[0] - pressures[1] * self.areas[1]
    }

    /// The end-stop force at length `l`, rate `ld` (positive: extending), and its derivatives in
    /// `l` and `ld`.
    pub(crate) fn stop_force(&self, l: f64, ld: f64) -> (f64, f64, f64) {
        let EndStop {
            stiffness: k,
            damping: c,
        } = self.end_stop;
        let (lo, hi) = (self.limits[0], self.limits[1]);
        if l < lo {
            let (d, dd) = (lo - l, -ld);
            let f = k * d + c * d * dd;
            if f > 0.0 {
                return (f, -(k + c * dd), -c * d);
            }
        } else if l > hi {
            let (d, dd) = (l - hi, ld);
            let f = k * d + c * d * dd;
            if f > 0.0 {
                return (-f, -(k + c * dd), -c * d);
            }
        }
        (0.0, 0.0, 0.0)
    }

    /// The total force on the pins (positive: extending) at pressures, length and rate.
    #[inline]
    pub(crate) fn force(&self, pressures: [f64; 2], l: f64, ld: f64) -> f64 {
        self.pressure_force(pressures) - self.friction.force(ld).0 + self.stop_force(l, ld).0
    }

    /// $\partial F/\partial l$ and $\partial F/\partial \dot l$.
    pub(crate) fn force_slopes(&self, l: f64, ld: f64) -> (f64, f64) {
        let (_, sl, sld) = self.stop_force(l, ld);
        (sl, sld - self.friction.force(ld).1)
    }
}
