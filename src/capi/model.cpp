// C API: rover_model_*.
#include <cstring>

#include "capi/capi.hpp"
#include "util/json.hpp"

using namespace rover;
using namespace rover::capi;

namespace {

std::size_t index_of(const char *name) {
    require(name, "name");
    std::size_t i = param_index(name);
    if (i == kParamCount) fail(ROVER_E_INVALID_ARGUMENT, std::string("unknown parameter '") + name + "'");
    return i;
}

rover_model *make(const Params &p) { return new rover_model{make_model(p)}; }

}  // namespace

extern "C" {

int rover_model_create(rover_model **out) {
    return guard(__func__, [&] {
        require(out, "out");
        *out = make(Params());
    });
}

int rover_model_create_from_json(rover_model **out, const char *json, size_t len) {
    return guard(__func__, [&] {
        require(out, "out");
        require(json, "json");
        *out = make(params_from_json(std::string_view(json, len), "parameter document"));
    });
}

int rover_model_create_from_file(rover_model **out, const char *path) {
    return guard(__func__, [&] {
        require(out, "out");
        require(path, "path");
        *out = make(params_from_file(path));
    });
}

int rover_model_clone(rover_model **out, const rover_model *model) {
    return guard(__func__, [&] {
        require(out, "out");
        *out = make(require(model, "model").model->params);
    });
}

void rover_model_destroy(rover_model *model) { delete model; }

int rover_model_set(rover_model *model, const char *name, double value) {
    return guard(__func__, [&] {
        rover_model &m = require(model, "model");
        std::size_t i = index_of(name);
        Params p = m.model->params;
        p.set(i, value);
        m.model = make_model(p);
    });
}

int rover_model_get(const rover_model *model, const char *name, double *out) {
    return guard(__func__, [&] {
        const rover_model &m = require(model, "model");
        require(out, "out");
        *out = m.model->params.get(index_of(name));
    });
}

size_t rover_model_param_count(void) { return kParamCount; }

int rover_model_param_info(size_t index, const char **name, const char **unit, double *min, double *max,
                           int *is_integer) {
    return guard(__func__, [&] {
        if (index >= kParamCount) {
            fail(ROVER_E_INVALID_ARGUMENT,
                 "index = " + std::to_string(index) + " is outside [0, " + std::to_string(kParamCount - 1) + "]");
        }
        const ParamInfo &p = param_table()[index];
        if (name) *name = p.name;
        if (unit) *unit = p.unit;
        if (min) *min = p.min;
        if (max) *max = p.max;
        if (is_integer) *is_integer = p.integer ? 1 : 0;
    });
}

int rover_model_to_json(const rover_model *model, char *buf, size_t cap, size_t *needed) {
    return guard(__func__, [&] {
        const rover_model &m = require(model, "model");
        if (!buf && !needed) fail(ROVER_E_INVALID_ARGUMENT, "arguments 'buf' and 'needed' are both NULL");
        std::string text = params_to_json(m.model->params);
        if (needed) *needed = text.size() + 1;
        if (!buf) return;
        if (cap < text.size() + 1) {
            fail(ROVER_E_INVALID_ARGUMENT, "buffer of " + std::to_string(cap) + " bytes is too small; " +
                                               std::to_string(text.size() + 1) + " are needed");
        }
        std::memcpy(buf, text.c_str(), text.size() + 1);
    });
}

int rover_model_save(const rover_model *model, const char *path) {
    return guard(__func__, [&] {
        const rover_model &m = require(model, "model");
        require(path, "path");
        io::write_atomic(path, params_to_json(m.model->params));
    });
}

int rover_model_fingerprint(const rover_model *model, uint64_t *out) {
    return guard(__func__, [&] {
        const rover_model &m = require(model, "model");
        require(out, "out");
        *out = m.model->params.fingerprint();
    });
}

}  // extern "C"
