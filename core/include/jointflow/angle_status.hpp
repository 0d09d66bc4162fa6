#pragma once
// The status of every angle output: AngleOutput::status, JointAngle.status on the wire (its
// numeric code), the angle CSV's status column (its label). One place for what it is decided
// from and the one function that decides it; AngleFusion (and so jointflow-offline, Pipeline and
// lockstep) and jointflow-fusion's live status samples all take it from decide_angle_status().
//
// Inputs (AngleStatusInputs), each set by the part that knows it:
//   - the parameters in use and the fit status of the update that installed or last confirmed
//     them: AngleFusion::adopt(), from the fitter's ParamsUpdate;
//   - whether those parameters are current (ParamsFreshness): offline and in lockstep the fitter
//     is in step with the fusion by construction, so always Current; live, core::LiveAdoption
//     decides it at each boundary (live_adoption.hpp) and jointflow-fusion hands it to
//     AngleFusion::set_params_freshness();
//   - sensor liveness: a sensor of the joint has stopped sending (core::SensorLiveness,
//     sensor_liveness.hpp, fed by jointflow-fusion in live mode). No pair can be made then, so
//     there is no angle: the output is a status sample with NaN angles.
//
// Precedence, first match wins (what each status promises is in the enum below):
//   1. a sensor is lost                              -> SensorLost
//   2. no parameters in use                          -> Initialising
//   3. parameters in use, not current                -> Stale
//   4. in use and current, from a post-slip refit    -> SlipRecovery
//   5. in use and current, last window held          -> Held
//   6. in use and current, otherwise (fitted)        -> Tracking
// Why this order: a lost sensor means no angle at all, which outranks anything said about the
// parameters; without parameters there is no angle either (NaN), whatever the fitter's freshness;
// stale parameters may be of any fit status, and the operator must see first that they may be old.
#include <cstdint>
#include <string>

#include "jointflow/params_update.hpp"

namespace jointflow {

// Wire codes (JointAngle.status, idl/jointflow.idl) and CSV labels (to_string): fixed, append only.
enum class AngleStatus : std::uint8_t {
  Initialising = 0,  // no parameters yet: angle fields are NaN
  Tracking = 1,      // parameters from a fitted window in use
  Held = 2,          // the last window was held (low excitation); older parameters in use
  SlipRecovery = 3,  // parameters from a post-slip refit in use
  Stale = 4,         // live: the parameters in use are not known to be current (ParamsFreshness)
  // A status sample, not an angle (angle fields NaN): a sensor of the joint has stopped sending,
  // so no pair and no angle can be made. AngleOutput.lost_sensors names it; SensorLiveness
  // (sensor_liveness.hpp) decides. Angles resume with their own status once it is heard again.
  SensorLost = 5,
};

// Whether the parameters in use are the fitter's current ones. Stale (live only, decided by
// LiveAdoption): the fitter's newest update is more than live.stale_after_boundaries boundaries
// old, or names a sample this fusion never saw, or comes from a fitter session that has been
// replaced by one that has no parameters yet.
enum class ParamsFreshness : std::uint8_t { Current, Stale };

struct AngleStatusInputs {
  bool has_params = false;                          // parameters are in use
  FitStatus fit_status = FitStatus::Initialising;   // of the update that installed or confirmed them
  ParamsFreshness freshness = ParamsFreshness::Current;
  bool sensor_lost = false;                         // a sensor of the joint is not heard
};

// The status for these inputs, by the precedence above.
AngleStatus decide_angle_status(const AngleStatusInputs& in);

const char* to_string(AngleStatus status);
const char* to_string(ParamsFreshness freshness);
// Name of a wire code of AngleStatus (JointAngle.status), or `none` when it is not one.
const char* angle_status_name(int code, const char* none = "unknown");
// The status as written in the angle CSV: to_string(status), and for SensorLost
// "sensor_lost:<lost_sensors>" (e.g. "sensor_lost:thigh+shank"), so the row names the sensor
// (a ',', '"' or line break of a sensor id becomes '_': the CSV has no quoting).
std::string angle_status_label(AngleStatus status, const std::string& lost_sensors);

}  // namespace jointflow
