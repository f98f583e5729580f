// Umbrella header of the pronk node runtime (see docs/runtime.md).
#pragma once

#include "pronk/msgs/all.hpp"
#include "pronk/runtime/context.hpp"
#include "pronk/runtime/convert.hpp"
#include "pronk/runtime/generic.hpp"
#include "pronk/runtime/graph.hpp"
#include "pronk/runtime/lifecycle.hpp"
#include "pronk/runtime/log.hpp"
#include "pronk/runtime/names.hpp"
#include "pronk/runtime/node.hpp"
#include "pronk/runtime/params.hpp"
#include "pronk/runtime/qos.hpp"
#include "pronk/runtime/signals.hpp"
#include "pronk/runtime/time.hpp"
