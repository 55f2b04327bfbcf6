/**
 * @file rover.h
 * @brief Umbrella header: includes the whole public C API of rover-mdp.
 */
#ifndef ROVER_MDP_ROVER_H
#define ROVER_MDP_ROVER_H

#include "rover-mdp/common.h"
#include "rover-mdp/model.h"
#include "rover-mdp/sim.h"
#include "rover-mdp/policy.h"
#include "rover-mdp/evaluate.h"
#include "rover-mdp/stats.h"
#include "rover-mdp/learner.h"
#include "rover-mdp/batch.h"

#endif /* ROVER_MDP_ROVER_H */
