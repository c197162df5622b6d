#pragma once
/// \file
/// The contact policy of a tire that touches no road: frequency analysis, inflation, free
/// flight. tire::TireSystem<E, NoContact> has no contact model, ground or bristle anchors.

namespace fetire::contact {

/// No road contact.
struct NoContact {};

} // namespace fetire::contact
