// The one list of model parameters. Everything else is derived from it:
// the index enum P, the Params table (names, units, ranges, defaults,
// descriptions), validation of each value, JSON load and dump, the
// fingerprint (whose order is this list's order), the raw fields of Model
// that the simulator reads (sim/model.hpp), rover_model_param_count/_info and
// `rover-mdp params show`. tests/docs/check_model_doc.py checks the table of
// defaults in docs/model.md against this file and the built library.
//
// X(field, unit, min, max, kind, default, description)
//   field        the C++ field of rover::ParamFields and, spelled the same,
//                the parameter's name in files, in rover_model_set() and in
//                the CLI
//   unit         "h", "Ah", "Ah/h", "M" or "1"
//   min, max     closed range every value must lie in
//   kind         REAL (a double) or INTEGER (a double holding an integer;
//                an int in ParamFields)
//   default      the built-in value (docs/model.md says why)
//   description  one line, for people
//
// The order is the fingerprint's and the JSON dump's: append new parameters
// at the end. The first kFingerprintCore (params.hpp) always enter the
// fingerprint; the later ones (the model variants) only when they differ
// from their default, so a default keeps every existing fingerprint
// (docs/formats.md). Rules that tie two
// parameters together (min <= max, energies <= capacity) are code, in
// Params::validate (params.cpp).
#pragma once

// clang-format off
#define ROVER_PARAMS(X) \
    X(day_length, "h", 1.0, 1000.0, REAL, 12.0, "length of the day between two communications") \
    X(battery_capacity, "Ah", 0.1, 1000.0, REAL, 10.0, "battery capacity; the charge during the solar window") \
    X(battery_initial, "Ah", 0.0, 1000.0, REAL, 9.56, "battery charge at the start of the day") \
    X(storage_capacity, "M", 0.0, 64.0, INTEGER, 4.0, "free data storage at the start of the day, in units of 1 M") \
    X(picture_time_min, "h", 1e-3, 24.0, REAL, 0.153, "shortest duration of a picture") \
    X(picture_time_max, "h", 1e-3, 24.0, REAL, 0.242, "longest duration of a picture") \
    X(picture_energy, "Ah", 0.0, 1000.0, REAL, 0.0474, "battery used by a picture") \
    X(picture_storage_probability, "1", 0.0, 1.0, REAL, 0.394, "probability that a picture fills one unit of storage") \
    X(spectrometer_time_min, "h", 1e-3, 24.0, REAL, 0.107, "shortest duration of a spectrometer run") \
    X(spectrometer_time_max, "h", 1e-3, 24.0, REAL, 0.227, "longest duration of a spectrometer run") \
    X(spectrometer_energy, "Ah", 0.0, 1000.0, REAL, 0.247, "battery used by a spectrometer run") \
    X(spectrometer_success_easy, "1", 0.0, 1.0, REAL, 0.918, "probability that a run gives satisfactory data at an easy site") \
    X(spectrometer_success_medium, "1", 0.0, 1.0, REAL, 0.676, "probability that a run gives satisfactory data at a medium site") \
    X(spectrometer_success_hard, "1", 0.0, 1.0, REAL, 0.32, "probability that a run gives satisfactory data at a hard site") \
    X(wait_time, "h", 1e-3, 24.0, REAL, 0.25, "duration of one wait") \
    X(wait_recharge_rate, "Ah/h", 0.0, 1000.0, REAL, 0.0931, "charging rate while waiting outside the solar window") \
    X(traverse_time_min, "h", 1e-3, 24.0, REAL, 0.152, "shortest traversal to the next site") \
    X(traverse_time_max, "h", 1e-3, 24.0, REAL, 0.179, "longest traversal to the next site") \
    X(traverse_energy_rate, "Ah/h", 0.0, 1000.0, REAL, 14.8, "battery used per hour of driving") \
    X(reward_pictures0_spectrometer0, "1", 0.0, 1000.0, REAL, 0.0, "f(0 pictures, no spectrometer data)") \
    X(reward_pictures1_spectrometer0, "1", 0.0, 1000.0, REAL, 0.541, "f(1 picture, no spectrometer data)") \
    X(reward_pictures2_spectrometer0, "1", 0.0, 1000.0, REAL, 1.082, "f(2 pictures, no spectrometer data)") \
    X(reward_pictures0_spectrometer1, "1", 0.0, 1000.0, REAL, 1.93, "f(0 pictures, spectrometer data)") \
    X(reward_pictures1_spectrometer1, "1", 0.0, 1000.0, REAL, 2.471, "f(1 picture, spectrometer data)") \
    X(reward_pictures2_spectrometer1, "1", 0.0, 1000.0, REAL, 3.012, "f(2 pictures, spectrometer data)") \
    X(start_importance, "1", 0.0, 9.0, INTEGER, 0.0, "importance of the site where the day starts") \
    X(start_difficulty, "1", 0.0, 2.0, INTEGER, 0.0, "difficulty of the site where the day starts (0 easy, 1 medium, 2 hard)") \
    X(investigate_max_spectrometer_runs, "1", 0.0, 1000.0, INTEGER, 0.0, "spectrometer runs the investigate macro makes at most (0: no limit)") \
    X(candidate_sites, "1", 1.0, 8.0, INTEGER, 1.0, "candidate next sites the rover sees and chooses among when it leaves") \
    X(candidate_importance_correlation, "1", 0.0, 1.0, REAL, 0.0, "probability that a candidate has the importance of the site being left") \
    X(hidden_difficulty, "1", 0.0, 1.0, INTEGER, 0.0, "1: the rover sees a noisy indication of a site's difficulty, not the difficulty") \
    X(difficulty_indication_accuracy, "1", 0.0, 1.0, REAL, 0.6, "probability that the indication of a hidden difficulty is right")
// clang-format on
