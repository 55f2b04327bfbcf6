/**
 * @file experimental.h
 * @brief The experimental tier: API families that are still settling.
 *
 * Define ROVER_MDP_EXPERIMENTAL before including this header (or any
 * rover-mdp header) to see them:
 *
 * @code
 * #define ROVER_MDP_EXPERIMENTAL
 * #include <rover-mdp/experimental.h>
 * @endcode
 *
 * Without the macro this header declares nothing beyond rover.h. Every
 * declaration it brings in is exported under the version node
 * ROVER_MDP_EXPERIMENTAL, outside the ABI promise: it may change or
 * disappear in any release, and a program built against an older
 * experimental function fails at load time rather than silently when it
 * does (docs/abi.md, "Experimental interfaces"). A function graduates by
 * moving out of the guarded block into a stable header and a
 * ROVER_MDP_1.x node.
 */
#ifndef ROVER_MDP_EXPERIMENTAL_H
#define ROVER_MDP_EXPERIMENTAL_H

#include "rover-mdp/rover.h"

/* Each family lives in its own header, its declarations guarded by
   ROVER_MDP_EXPERIMENTAL; this umbrella includes them all. */
#include "rover-mdp/solver.h"
#include "rover-mdp/learners.h"
#include "rover-mdp/variants.h"
#include "rover-mdp/batch.h"
#include "rover-mdp/benchmark.h"
#include "rover-mdp/progress.h"

#endif /* ROVER_MDP_EXPERIMENTAL_H */
