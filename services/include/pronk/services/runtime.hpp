// Umbrella header of the pronk node runtime (see docs/runtime.md).
#pragma once

#include "pronk/msgs/all.hpp"
#include "pronk/services/context.hpp"
#include "pronk/services/convert.hpp"
#include "pronk/services/generic.hpp"
#include "pronk/services/graph.hpp"
#include "pronk/services/lifecycle.hpp"
#include "pronk/services/log.hpp"
#include "pronk/services/names.hpp"
#include "pronk/services/node.hpp"
#include "pronk/services/params.hpp"
#include "pronk/services/qos.hpp"
#include "pronk/services/signals.hpp"
#include "pronk/services/time.hpp"
