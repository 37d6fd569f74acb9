// The descriptor models of the problem catalogue (docs/catalogue.md), built in code for tests,
// benchmarks and examples. Every function returns a finalized model with gravity (0, -9.81) and
// the initial state of the bodies set (q0 and v0 on the constraint manifold). Links are uniform
// rods along their body x axis: half-length l, inertia m l^2 / 3 about the centre (as in
// docs/catalogue.md), centre of mass at distance l from the proximal pin.
//
// Sign of the multipliers: with M q'' - Phi_q^T lambda = f, a joint Phi = (point on body i) -
// (point on body j) has multipliers = force of body j on body i. The ground pins are written
// (link) - (ground), the joints between links (proximal link) - (distal link) as Suh writes the
// elbow; see each function.
#pragma once

#include "dae/descriptor_model.h"

namespace dae {

// PD: body "rod" (mass m, half-length l), revolute joint "pin" between the rod's point (-l, 0)
// and the ground origin, so the centre is at l (cos theta, sin theta); one torque input "u" on
// the rod. "pin.fx", "pin.fy" are the force of the ground on the rod (Suh's lambda with opposite
// sign: hanging at rest pin.fy = +m g).
DescriptorModel MakePendulum(double m, double l, double theta0, double omega0);

// MP: bodies "link1", "link2"; joint "shoulder" (link1's (-l1, 0) to the ground origin) and
// "elbow" (link1's (l1, 0) minus link2's (-l2, 0): Suh's rows 3 and 4, multipliers = force of
// link 2 on link 1); absolute torques "u1" on link1 and "u2" on link2; at rest.
DescriptorModel MakeTwoLinkArm(double m1, double l1, double m2, double l2, double th1,
                               double th2);

// SM: bodies "mass1", "mass2" at (x0, 0, 0) moving with (v0, 0, 0); translational joints
// "guide1", "guide2" (the ground as body i with its axis through the origin along x, the mass
// centre as body j's point: Phi = [y, -theta], "guideK.fn" = m_K g carries the weight, "guideK.m"
// = 0); zero-length springs "spring1" (k1), "spring2" (k2) from each mass centre to the ground
// origin; constraint "tie" Phi = x1 - x2 = 0, so m1 x1'' = -k1 x1 + u + tie.f and
// m2 x2'' = -k2 x2 - tie.f (Suh's printed lambda is -tie.f; the costs use lambda^2); force input
// "u" along x on mass1. The masses' inertia (they do not rotate) is that of a unit square
// block, m / 6. lambda = [guide1.fn, guide1.m, guide2.fn, guide2.m, tie.f], as in
// problems/minimal/minimal_sliding_masses.h.
DescriptorModel MakeSlidingMasses(double m1, double k1, double m2, double k2, double x0,
                                  double v0);

// CH-N: n links "link1".."linkN" (m = 1, half-length 0.25), joint "joint1" (link1's (-l, 0) to
// the ground origin: force of the ground on link 1) and "jointK" (link K-1's (l, 0) minus link
// K's (-l, 0): force of link K on link K-1); absolute torques "u1".."uN"; all links at
// theta = -pi/2 + 0.3, at rest. Throws common::InputError for n < 1.
DescriptorModel MakeChain(int n);

}  // namespace dae
