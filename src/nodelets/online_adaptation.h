#pragma once
/// @file The online adapter's state (train/online_adapter.h) in the nodelet's outputs: a frame's
/// FusionStats and /diagnostics.

#include <string>

#include <diagnostic_updater/DiagnosticStatusWrapper.h>

#include "listereo/FusionStats.h"
#include "listereo/train/online_adapter.h"

namespace listereo::nodelets {

/// The adapter's state into a frame's stats (the adaptation_* fields).
void setAdaptationStats(const train::OnlineAdapterState& a, FusionStats& stats);

/// The same state as /diagnostics key-values.
void addAdaptationDiagnostics(const train::OnlineAdapterState& a, diagnostic_updater::DiagnosticStatusWrapper& stat);

}  // namespace listereo::nodelets
