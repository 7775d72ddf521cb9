/* What a coded table value is (format-spec 6.6): optical depth itself, opacity,
 * or scaled opacity -- a map of tau whose uniform steps bound the error of
 * exp(-k tau) for every density scale k in [1/4, 4] at once.  Codecs 3, 4 and
 * 5 quantize the mapped value; their encoders judge samples by the metric. */
#ifndef VXT_VALUEMAP_H
#define VXT_VALUEMAP_H

#include "internal.h"

/* The density scales VXT_ERROR_SCALES covers: [1/VXT__SCALE_SPAN, VXT__SCALE_SPAN]. */
#define VXT__SCALE_SPAN 4.0

/* The coded value of an optical depth under a metric's map (tau itself for
 * VXT_ERROR_TAU, 1 - exp(-tau) for VXT_ERROR_TRANSMITTANCE). */
double vxt__vmap_code(vxt_error_metric m, double tau);
/* The optical depth a decoder hands out for coded value v, binary64: the
 * inverse map, with the floor that keeps it finite (quantum q). */
double vxt__vmap_tau(vxt_error_metric m, double v, double q);
/* The metric's error between two optical depths: |a - b|, |exp(-a) - exp(-b)|,
 * or the largest |exp(-k a) - exp(-k b)| over the scales. */
double vxt__metric_error(vxt_error_metric m, double a, double b);

#endif
