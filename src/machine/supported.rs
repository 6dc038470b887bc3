//! [`SupportedMachine`]: a chain levelled on its supports, plus the machine's other elements.

use super::levelling::{Levelling, Support};
use super::Machine;
use crate::chain::MultibodyChain;
use crate::elements::{Element, IntoElement};
use crate::error::{check_finite_slice, Result};
use crate::spatial::{Scalar, Transform};
use crate::system::MechanicalSystem;

/// A machine standing level on its tyres or outriggers: a [`MechanicalSystem`] whose first
/// elements are [`SupportSpring`](crate::elements::SupportSpring)s levelled at a configuration
/// $q_0$ (see the [module documentation](super) for the math), followed by the machine's other
/// elements (cylinders locked at $q_0$, springs, loads). Every analysis comes through the
/// [`Machine`] trait.
///
/// The machine's numbers are of the chain's scalar `T` (`f64` by default): levelled in
/// [`Dual`](crate::spatial::Dual) numbers, the loads and free heights carry their derivatives
/// (the [`sensitivity`](crate::sensitivity) module builds machines so); the analyses of
/// [`Machine`] take `f64` machines.
///
/// ```
/// use excavator_dynamics::prelude::*;
/// use excavator_dynamics::machine::{Support, SupportedMachine};
///
/// // A 1 t platform (heave, roll, pitch) on four springs, its centre of mass 0.5 m forward.
/// let chain = SerialChain::builder()
///     .frame("heave", Transform::identity(), Joint::prismatic(Vec3::unit_z()), RigidBody::massless())
///     .frame("roll", Transform::identity(), Joint::revolute(Vec3::unit_x()), RigidBody::massless())
///     .frame("pitch", Transform::identity(), Joint::revolute(Vec3::unit_y()),
///            RigidBody::cuboid(1000.0, Vec3::new(0.5, 0.0, 0.0), 3.0, 2.0, 0.5))
///     .build()?;
/// let pads = [(1.5, 1.0), (1.5, -1.0), (-1.5, 1.0), (-1.5, -1.0)];
/// let supports = pads.map(|(x, y)| Support::new(format!("pad {x} {y}"), 2, Vec3::new(x, y, 0.25), 1e6));
/// let machine = SupportedMachine::new(chain, &[0.0; 3], supports)?;
/// let loads = machine.support_loads();
/// assert!((loads.iter().sum::<f64>() - 1000.0 * 9.80665).abs() < 1e-9);   // the weight
/// assert!((loads[0] - loads[2] - 1000.0 * 9.80665 * 0.5 / 3.0).abs() < 1e-9); // front heavier
/// let q = machine.static_equilibrium()?;   // level: heave only, no roll or pitch
/// assert!(q[1].abs() < 1e-12 && q[2].abs() < 1e-12);
/// # Ok::<(), excavator_dynamics::Error>(())
/// ```
#[derive(Debug, Clone)]
pub struct SupportedMachine<C: MultibodyChain<T>, T: Scalar = f64> {
    system: MechanicalSystem<C, T>,
    level_q: Vec<f64>,
    loads: Vec<T>,
    levelling: Levelling<T>,
}

impl<T: Scalar, C: MultibodyChain<T>> SupportedMachine<C, T> {
    /// The machine `chain` on `supports`, levelled at `level_q`: the supports become the
    /// system's first elements, with the free heights that carry the machine's weight level at
    /// `level_q`. Add the other elements with [`with_element`](Self::with_element); internal
    /// ones (between two bodies: cylinders, joint springs) leave the levelling exact, because
    /// their forces cancel in the balance of the whole machine.
    ///
    /// # Errors
    /// Bad `level_q`; a support that is not valid as a
    /// [`SupportSpring`](crate::elements::SupportSpring) or not stiff; those of
    /// levelling ([`Error::InvalidParameter`](crate::Error::InvalidParameter) naming `supports`
    /// if the weight acts outside the support polygon: the machine tips).
    pub fn new(
        chain: C,
        level_q: &[f64],
        supports: impl IntoIterator<Item = Support<T>>,
    ) -> Result<Self> {
        check_finite_slice("level_q", level_q, chain.dof())?;
        let mut system = MechanicalSystem::new(chain);
        for s in supports {
            system.add_element(s.spring()?)?;
        }
        let n = system.elements().len();
        let levelling = Levelling::new(system.chain(), n);
        let mut machine = SupportedMachine {
            system,
            level_q: level_q.to_vec(),
            loads: vec![T::zero(); n],
            levelling,
        };
        machine.update_in_place(level_q, |_| Ok(()), |_, _| Ok(()))?;
        Ok(machine)
    }

    /// The machine with one more element (builder form of [`add_element`](Self::add_element)).
    ///
    /// # Errors
    /// As [`MechanicalSystem::add_element`].
    pub fn with_element(mut self, element: impl IntoElement<T>) -> Result<Self> {
        self.add_element(element)?;
        Ok(self)
    }

    /// Adds an element after the supports ([`MechanicalSystem::add_element`]). The levelling
    /// stays as it is: an element to the ground other than the supports, loaded at the levelled
    /// configuration, tilts the machine.
    ///
    /// # Errors
    /// As [`MechanicalSystem::add_element`].
    pub fn add_element(&mut self, element: impl IntoElement<T>) -> Result<()> {
        self.system.add_element(element)
    }

    /// The load of each support at the levelled configuration, N, in the order of the
    /// supports: they sum to the machine's weight along z.
    pub fn support_loads(&self) -> &[T] {
        &self.loads
    }

    /// The number of supports (the system's first elements).
    pub fn support_count(&self) -> usize {
        self.loads.len()
    }

    /// The frame placements at the levelled configuration `level_q` (those of
    /// [`frame_transforms`](crate::kinematics::frame_transforms)), e.g. to measure the pin
    /// distances at which cylinders lock.
    pub fn levelled_placements(&self) -> &[Transform<T>] {
        self.levelling.placements()
    }

    /// The configuration at which the machine is levelled.
    pub fn levelled_q(&self) -> &[f64] {
        &self.level_q
    }

    /// The machine's chain.
    pub fn chain(&self) -> &C {
        self.system.chain()
    }

    /// The machine's system (supports first, then the other elements).
    pub fn into_system(self) -> MechanicalSystem<C, T> {
        self.system
    }

    /// Changes the machine in place and levels it again at `level_q`: `chain` changes the
    /// chain's bodies and placements (not its structure), then the supports are levelled at
    /// `level_q`, then `others` updates the other elements from the kinematics of `level_q`
    /// (e.g. relocks cylinders). The result equals the machine built afresh from the changed
    /// parts, bit for bit; nothing is allocated if the closures allocate nothing.
    ///
    /// # Errors
    /// Bad `level_q`; those of the closures and of levelling; the machine is then left
    /// part-updated (rebuild it, or update it back).
    pub(crate) fn update_in_place(
        &mut self,
        level_q: &[f64],
        chain: impl FnOnce(&mut C) -> Result<()>,
        others: impl FnOnce(&[Transform<T>], &mut [Element<T>]) -> Result<()>,
    ) -> Result<()> {
        check_finite_slice("level_q", level_q, self.system.dof())?;
        self.level_q.copy_from_slice(level_q);
        let SupportedMachine {
            system,
            level_q,
            loads,
            levelling,
        } = self;
        system.update_in_place(|c, elements| {
            chain(c)?;
            let (supports, rest) = elements.split_at_mut(loads.len());
            levelling.level(c, level_q, supports, loads)?;
            others(levelling.placements(), rest)
        })
    }
}

impl<C: MultibodyChain> Machine for SupportedMachine<C> {
    type Chain = C;

    #[inline]
    fn system(&self) -> &MechanicalSystem<C> {
        &self.system
    }

    fn level_q(&self) -> &[f64] {
        &self.level_q
    }
}
