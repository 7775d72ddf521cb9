/* Internal declarations, by subsystem: alloc.h (allocation, buffers,
 * diagnostics), bytes.h (checked arithmetic, byte order, binary16),
 * model.h (the texture, its geometry and levels), container.h (the
 * container's constants).  Files include this for all of them. */
#ifndef VXT_INTERNAL_H
#define VXT_INTERNAL_H

#include "alloc.h"
#include "bytes.h"
#include "container.h"
#include "model.h"

#endif
