#pragma once
/// \file
/// Umbrella header of the road contact (33.3.3, 33.5-33.7): the ContactLaw seam, the policy
/// of no contact (no_contact.hpp) and two laws (brush with Stribeck friction, regularized
/// Coulomb), the bristle layout on the tread with its grooves, the bristle tip kinematics,
/// and the contact of a tire with a road as element loads, with its outputs (33.3.11).
/// Theory: docs/theory/contact.md.
#include "fetire/contact/concepts.hpp"
#include "fetire/contact/no_contact.hpp"
#include "fetire/contact/brush_stribeck.hpp"
#include "fetire/contact/regularized_coulomb.hpp"
#include "fetire/contact/bristle_layout.hpp"
#include "fetire/contact/bristle_tip.hpp"
#include "fetire/contact/road_contact.hpp"
