#pragma once
// Derived figures and the speed-ratio diagram, computed by the general solver from the
// data (never typed in): the checks of pergear-transmission.md "Derived figures".
//
// Inputs : a Transmission; the wheel radius, an engine speed and a vehicle speed for
//          the figures that need them (NaN radius: those figures are left out).
// Outputs: named figures (key, value, unit, description), in a fixed order; and, for
//          the thesis' fig. 3.3, Itot = w_wheels / w_engine against the variator ratio
//          Ivar = w_traction_motor / w_generator, sampled per mode.
// Figures that need a particular member or mode are left out when the data has none:
// members are found by role (engine, generator, traction_motor, wheels) and by thesis
// symbol ("2", "3"), modes by role (input_split, compound_split, lockup).
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "transmission/transmission.h"

namespace hevsim::transmission {

struct FigureInputs {
  double wheel_radius_m = std::numeric_limits<double>::quiet_NaN();
  double shift_engine_speed_rpm = 4000.0;  // for the vehicle speed at the 1->2 shift
  double lockup_vehicle_speed_kmh = 100.0; // for the engine speed in mode 3
};

struct Figure {
  std::string key;
  double value;
  std::string unit;
  std::string description;
};

std::vector<Figure> derived_figures(const Transmission& t, const FigureInputs& in = {});
// The value of one figure by key (NaN when absent).
double figure(const std::vector<Figure>& figures, const std::string& key);

struct DiagramPoint {
  double ivar;  // w_traction_motor / w_generator
  double itot;  // w_wheels / w_engine
};
struct DiagramSeries {
  std::string mode;
  std::vector<DiagramPoint> points;  // in order of increasing Itot; |Ivar| <= ivar_limit
  double electric_ivar = std::numeric_limits<double>::quiet_NaN();  // vertical asymptote (w_engine = 0)
  double asymptote_itot = std::numeric_limits<double>::quiet_NaN(); // horizontal asymptote (w_generator = 0)
};
// Needs members with roles engine, wheels, generator and traction_motor.
std::vector<DiagramSeries> speed_ratio_diagram(const Transmission& t, int samples = 400, double itot_max = 1.0,
                                               double ivar_limit = 20.0);

// The transmission as `hevsim transmission --json` and the Python module show it: name, the
// inputs above, the derived figures by key, the fixed-ratio modes (engine over wheels, and km/h
// per 1000 rpm where the radius is known), members, modes (engaged clutches, free members,
// degrees of freedom, with the engine held where a one-way clutch can hold it) and, with
// `diagram`, the speed-ratio diagram.
nlohmann::json transmission_json(const Transmission& t, const FigureInputs& in, bool diagram);

}  // namespace hevsim::transmission
