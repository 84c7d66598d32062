/*
 * The pinned-pinned resonance of the rail between two fasteners.
 *
 * The track of the paper is continuously supported, but a real rail sits
 * on fasteners every d metres (the paper's 0.6 m, parameter d).  Its
 * pinned-pinned mode has a node at every fastener: the bay between two of
 * them bends as a simply supported beam of span d, in a half wavelength,
 * k = m pi / d for mode m (Knothe and Grassie, "Modelling of railway
 * track and vehicle/track interaction at high frequencies", Vehicle System
 * Dynamics 22 (1993) 209-262, §3).  The supports stand still at the nodes,
 * so the pad stiffness does not act; damping is left out (the undamped
 * natural frequency).
 *
 * A Timoshenko beam of bending stiffness EI, shear stiffness kappa GA,
 * mass rhoA and rotary inertia rhoI per length, in the mode w = W sin kx,
 * psi = Psi cos kx, has the frequency equation (Timoshenko, Phil. Mag. 41
 * (1921) 744-746; Han, Benaroya and Wei, J. Sound Vib. 225 (1999) 935-988,
 * the simply supported Timoshenko beam):
 *
 *     a w^4 - b w^2 + c = 0,   a = rhoA rhoI / (kappa GA),
 *     b = rhoA + (rhoI + EI rhoA / (kappa GA)) k^2,   c = EI k^4,
 *
 * whose lower root is the flexural branch.  It is taken as
 * w^2 = 2 c / (b + sqrt(b^2 - 4 a c)), which has no cancellation and
 * gives the Euler-Bernoulli w^2 = EI k^4 / rhoA as a -> 0 and the shear
 * and rotary terms vanish.
 */
#include "model.h"

#include <math.h>

int
rail_pinned_pinned(const rail_params *p, double span_m, int mode,
    double *f_hz)
{
	double k, G, b, c, disc;

	if (!(span_m > 0) || !isfinite(span_m))
		return rail_fail("fastener spacing %g m: must be positive",
		    span_m);
	if (mode < 1)
		return rail_fail("pinned-pinned mode %d: must be at least 1",
		    mode);
	k = mode * M_PI / span_m;
	G = p->GA * p->kappa;
	if (!(G > 0) || !(p->EI > 0) || !(p->rhoA > 0) || !(p->rhoI >= 0))
		return rail_fail("pinned-pinned: EI, GA kappa and rhoA must be "
		    "positive, rhoI not negative");
	b = p->rhoA + (p->rhoI + p->EI * p->rhoA / G) * k * k;
	c = p->EI * k * k * k * k;
	/* With u = rhoI k^2 and v = EI rhoA k^2 / G, a c = u v and
	 * b^2 - 4 a c = (u - v)^2 + rhoA (rhoA + 2 u + 2 v) > 0: both branches
	 * are real, and the form below keeps its digits. */
	disc = (p->rhoI - p->EI * p->rhoA / G) * k * k;
	disc = disc * disc + p->rhoA * (p->rhoA + 2 * (b - p->rhoA));
	*f_hz = sqrt(2 * c / (b + sqrt(disc))) / (2 * M_PI);
	return 0;
}
