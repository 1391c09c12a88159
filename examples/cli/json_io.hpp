// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// Transitional: the JSON value type for examples/cli/stream.hpp until listen and replay move
/// to examples/cli/commands/. New code includes json/value.hpp and the readers it needs.
#pragma once

#include <ergohand/ergohand.hpp>
#include "json/value.hpp"
