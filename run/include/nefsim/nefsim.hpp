#pragma once
// Everything a program needs to describe, load, run and report a model: the frontend's
// objects, the shipped plants and controllers, and the run API. Include the narrower headers
// to compile less.

#include "nefsim/core/errors.hpp"
#include "nefsim/frontend/model_file.hpp"
#include "nefsim/frontend/network.hpp"
#include "nefsim/models/cart_pendulum.hpp"
#include "nefsim/models/control_metrics.hpp"
#include "nefsim/models/controllers.hpp"
#include "nefsim/models/lqr_controller.hpp"
#include "nefsim/models/node_model_types.hpp"
#include "nefsim/run/load.hpp"
#include "nefsim/run/map.hpp"
#include "nefsim/run/report_json.hpp"
#include "nefsim/run/run_folder.hpp"
#include "nefsim/run/run_report.hpp"
#include "nefsim/run/simulation.hpp"
#include "nefsim/run/sweep.hpp"
