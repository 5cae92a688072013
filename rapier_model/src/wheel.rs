//! The no-slip wheel as a rapier joint: a generic joint between the tail and
//! a fixed ground body that locks only the lateral axis of the tail's frame,
//! re-anchored at the wheel's current contact point before every step.
//!
//! The constraint is the Pfaffian one of eq. (2), −sin θ·ẋ + cos θ·ẏ − a·θ̇ = 0:
//! the velocity of the contact point C = T − a(cos θ, sin θ) along the tail's
//! lateral axis vanishes, forward rolling and turning about C stay free.
//! It is a velocity constraint, so the joint must not pull positions
//! anywhere:
//! - the joint's softness has zero stiffness (`natural_frequency = 0`), which
//!   (with damping ratio 1: a zero ratio would make rapier divide 0 by 0)
//!   makes rapier's position-error feedback (ERP) zero and the row a pure
//!   velocity row; the ground anchor left behind by the last step therefore
//!   exerts no pull;
//! - rapier applies the row's impulse on the tail at the ground anchor
//!   (projected on the tail's axis; `JointConstraintHelper::new` snaps the
//!   application point to body 2's frame along free axes), not at the tail's
//!   own anchor, so the ground anchor is moved to the current contact point
//!   before every step. Without that the impulse would act ever further
//!   behind the wheel and the constraint would no longer be eq. (2). Within
//!   a step's substeps the anchor lags by up to v·dt; the slip this leaves
//!   is first order in dt (see [`crate::model::SolverSettings`]).
//!
//! Body 1 is the tail, so the locked axis is the tail's local y (rapier
//! expresses a joint's axes in body 1's frame): the lateral direction turns
//! with the tail. The ground frame is given the tail's heading too, so the
//! two frames coincide and no angular error is ever measured (the angular
//! axis is free anyway).

use models::Params;
use rapier2d_f64::prelude::*;

/// The wheel joint and the ground body it holds on to.
#[derive(Debug, Clone, Copy)]
pub struct Wheel {
    joint: ImpulseJointHandle,
    /// Distance a (m) from the contact point back to T.
    a: f64,
}

impl Wheel {
    /// Adds a fixed ground body and the lateral-lock joint to the tail.
    pub(crate) fn attach(
        world: &mut PhysicsWorld,
        params: &Params,
        tail: RigidBodyHandle,
    ) -> Wheel {
        let ground = world.bodies.insert(RigidBodyBuilder::fixed().build());
        let mut joint = GenericJointBuilder::new(JointAxesMask::LIN_Y)
            .local_frame1(Pose::from_translation(Vector::new(-params.a, 0.0)))
            .softness(SpringCoefficients::new(0.0, 1.0))
            .build();
        joint.set_local_frame2(contact_frame(world, tail, params.a));
        let handle = world.impulse_joints.insert(tail, ground, joint, true);
        Wheel {
            joint: handle,
            a: params.a,
        }
    }

    /// Moves the ground anchor to the tail's current contact point and
    /// heading. Call before every step.
    pub fn reanchor(&self, world: &mut PhysicsWorld, tail: RigidBodyHandle) {
        let frame = contact_frame(world, tail, self.a);
        let joint = world
            .impulse_joints
            .get_mut(self.joint, false)
            .expect("the wheel joint is never removed");
        joint.data.set_local_frame2(frame);
    }
}

/// The world pose of the contact point, a behind the tail's origin T, with
/// the tail's heading. The ground body sits at the world origin unrotated,
/// so this is also the joint frame on the ground.
fn contact_frame(world: &PhysicsWorld, tail: RigidBodyHandle, a: f64) -> Pose {
    let tail_pose = world.bodies[tail].position();
    let contact = tail_pose.transform_point(Vector::new(-a, 0.0));
    Pose::from_parts(contact, tail_pose.rotation)
}
