// Everything a block implementation includes.
#pragma once

#include "engine/block/block_info.h"
#include "engine/block/fire_context.h"
#include "engine/block/setup_context.h"
#include "engine/core/time.h"
#include "engine/core/types.h"
#include "engine/core/value.h"
