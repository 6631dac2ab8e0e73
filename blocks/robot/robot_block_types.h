// Robot block types for the block registry, so the robot blocks can be built
// from a type name and parameter maps like the primitives (text-file
// diagrams, language bindings):
//
//   RegisterRobotBlockTypes();
//   auto arm = MakeBlock("flexible_joint_arm", "arm", {{"Kj", {150.0}}, {"q0", {0.1, 0.2}}});
//   auto f = MakeBlock("stribeck_friction", "friction", {}, {{"sign_mode", "exact"}});
//
// Types: flexible_joint_arm, contact_force_sensor, stribeck_friction,
// hybrid_reference, rigid_subsystem_controller, derivative_filter,
// joint_torque_controller, sliding_observer, friction_mrac.
//
// Every field of a block's Params struct is an optional parameter of the
// same name (the arm's and the rigid controller's ArmGeometry as m1, m2, l1,
// l2, g0), defaulting to the struct's value, so MakeBlock(type, name, {})
// builds the block its default constructor builds. Numbers: a scalar is one
// number, an int one integral number, a flag 0 or 1, a 2- or 5-vector one
// number (used for every entry) or all of them; the rigid controller's p_hat0
// takes exactly 5. sign_mode is the string "exact" or "tanh". Range checks
// stay in each Params::Validate, so those errors name the block as usual.
//
// Each type also saves its block (BlockRegistry::Save): the same table that
// reads every field writes it from the block's params(), exactly; p_hat0 is
// written only when the block was given one (absent, p_hat0_scale * p), so
// the rebuilt block's params() equal the saved one's.
//
// RegisterRobotBlockTypes is idempotent (types already present are left
// alone). Call it at start-up, before concurrent use: registration is not
// synchronized (see block_registry.h).
#pragma once

#include <blockwork/blocks/block_registry.h>

namespace blockwork::robot {

/// Adds the robot types to `registry`, skipping those it already has.
void RegisterRobotBlockTypes(BlockRegistry& registry = DefaultBlockRegistry());

}  // namespace blockwork::robot
