/* The domain of the impact commands (impact, fit-impact): their inputs checked against
 * sim/base/domain.h's bounds before the model sees them, and their outputs checked finite before
 * they are printed, so that neither ever prints inf or nan (docs/reliability.md). */
#ifndef ROLLSIM_TOOLS_IMPACT_DOMAIN_H
#define ROLLSIM_TOOLS_IMPACT_DOMAIN_H

#include <stdbool.h>
#include <stddef.h>

#include "sim/fit_impact.h"
#include "sim/impact.h"

#define RS_MAX_FIT_STARTS 100000   /* fit-impact --starts: memory and time known beforehand */

/* 0, or -1 with err naming the option and its range. */
int rs_impact_def_in_domain(const rs_impact_def *def, char *err, size_t errlen);
int rs_fit_impact_def_in_domain(const rs_fit_impact_def *def, char *err, size_t errlen);

/* 0 when every number of the answer is finite (the critical impulse ratio may be infinite: it
 * is printed as none), or -1 with err. */
int rs_impact_result_in_domain(const rs_impact_result *result, char *err, size_t errlen);
int rs_fit_impact_result_in_domain(const rs_fit_impact_def *def,
                                   const rs_fit_impact_result *result, char *err, size_t errlen);

#endif
