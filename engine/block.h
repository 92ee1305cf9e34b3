// Everything a block implementation includes.
#pragma once

#include "engine/block_info.h"
#include "engine/fire_context.h"
#include "engine/setup_context.h"
#include "engine/time.h"
#include "engine/types.h"
#include "engine/value.h"
