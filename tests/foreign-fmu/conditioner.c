/*
 * Conditioner: an FMI 2.0 Co-Simulation FMU written in plain C against the standard's headers
 * (fmi2Functions.h), without the kit's Rust export layer. It stands for the FMUs that other
 * tools export, so that the importers of the kit (the model-description reader, the master,
 * the `fmi` crate) meet constructs our own FMUs never use: every base type including an
 * Enumeration with its type definition, Boolean/Integer/String simple types, a display unit
 * with an offset, vendor and variable annotations, an alias, a Real with `derivative`, and
 * absent optional attributes. See modelDescription.xml beside this file.
 *
 * What it computes: it conditions a rudder angle u (rad) through a first-order lag. Per
 * communication step from t to t + h, with the inputs held at their values at t:
 *
 *     target = -u if mode = invert, else u
 *     y     <- y                                  if mode = hold
 *     y     <- target                             if response = instant
 *     y     <- y + (1 - exp(-h / T)) * (target - y)   otherwise (response = lag, exact for a
 *                                                  constant input)
 *     steps <- steps + 1
 *
 * and at every instant (after initialisation, after each step and after each set):
 *
 *     der_y = (target - y) / T, or 0 when mode = hold or response = instant
 *     above = y > threshold
 *     level = high (1) if y > threshold, low (-1) if y < -threshold, else inside (0)
 *     tag   = label
 *
 * rudder_conditioned is an alias of y (same Real value reference). oil_temperature is carried
 * for its display unit (degC over K) and enters no equation.
 *
 * Enumerations are set and got through fmi2SetInteger/fmi2GetInteger; a value that is not
 * one of the items is refused. Calls follow the FMI 2.0 co-simulation state machine; a call in
 * the wrong state logs "Illegal call sequence" and returns fmi2Error, and a refused call
 * changes nothing. FMU states can be got, set and serialised (native byte order: a serialised
 * state is for the same build). Model Exchange, directional derivatives, input and output
 * derivatives and asynchronous steps are not supported: those functions log why and return
 * fmi2Error. Memory comes from calloc/free (canNotUseMemoryManagementFunctions); the FMU
 * states an instance made and the master did not free are freed with the instance.
 *
 * Build: cc -shared -fPIC -O2 -Wall -Werror -ffp-contract=off -fvisibility=hidden
 *        -I<fmi2 headers> conditioner.c -o Conditioner.so -lm
 * (`cargo xtask package` does this and packs target/fixtures/Conditioner.fmu).
 */

#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2Functions.h"

#define GUID "{8d6c1f2e-5b7a-4c39-9e41-0f3a2b6d7c58}"
#define INSTANCE_MAGIC 0x434e4431u /* "CND1" */
#define STATE_MAGIC 0x434e5331u    /* "CNS1" */

/* Value references, per kind. */
enum { VR_U, VR_T, VR_THRESHOLD, VR_OIL_TEMPERATURE, VR_Y, VR_DER_Y, N_REAL };
enum { VR_RESPONSE, VR_MODE, VR_STEPS, VR_LEVEL, N_INTEGER };
enum { VR_ABOVE, N_BOOLEAN };
enum { VR_LABEL, VR_TAG, N_STRING };

/* Items of the enumeration types. */
enum { RESPONSE_LAG = 1, RESPONSE_INSTANT = 2 };
enum { MODE_PASS = 1, MODE_INVERT = 2, MODE_HOLD = 3 };
enum { LEVEL_LOW = -1, LEVEL_INSIDE = 0, LEVEL_HIGH = 1 };

typedef enum {
    INSTANTIATED,
    INITIALIZATION_MODE,
    STEP_COMPLETE,
    STEP_FAILED,
    TERMINATED
} MachineState;

/* Everything an FMU state saves: the variables and the time. */
typedef struct {
    double u, T, threshold, oil_temperature, y, der_y;
    int response, mode, steps, level, above;
    double time, start_time, stop_time;
    int stop_time_defined;
    char *label; /* owned */
} Values;

typedef struct SavedState SavedState;

typedef struct {
    unsigned magic;
    Values v;
    MachineState state;
    char *name; /* owned */
    fmi2CallbackFunctions functions;
    int logging_on;
    SavedState *states; /* the FMU states not yet freed, freed with the instance */
} Instance;

struct SavedState {
    unsigned magic;
    Values v;
    Instance *owner;
    SavedState *previous, *next;
};

/* ---------------------------------------------------------------------------------------- */
/* Helpers                                                                                  */

static char *copy_string(const char *text) {
    size_t n = strlen(text) + 1;
    char *copy = calloc(n, 1);
    if (copy != NULL) {
        memcpy(copy, text, n);
    }
    return copy;
}

static void log_message(const Instance *c, fmi2Status status, const char *category,
                        const char *format, ...) __attribute__((format(printf, 4, 5)));

static void log_message(const Instance *c, fmi2Status status, const char *category,
                        const char *format, ...) {
    char message[512];
    va_list args;
    if (status == fmi2OK && !c->logging_on) {
        return;
    }
    va_start(args, format);
    vsnprintf(message, sizeof message, format, args);
    va_end(args);
    /* The logger treats its format as printf's: pass the message as an argument. */
    c->functions.logger(c->functions.componentEnvironment, c->name, status, category, "%s",
                        message);
}

#define FAIL(c, ...) (log_message((c), fmi2Error, "logStatusError", __VA_ARGS__), fmi2Error)

/* The instance behind a component, or NULL if it is not one of ours. */
static Instance *instance_of(fmi2Component component) {
    Instance *c = component;
    if (c == NULL || c->magic != INSTANCE_MAGIC) {
        return NULL;
    }
    return c;
}

static const char *state_name(MachineState state) {
    switch (state) {
    case INSTANTIATED: return "instantiated";
    case INITIALIZATION_MODE: return "initialization mode";
    case STEP_COMPLETE: return "step complete";
    case STEP_FAILED: return "step failed";
    case TERMINATED: return "terminated";
    }
    return "unknown";
}

static fmi2Status illegal_call(const Instance *c, const char *function) {
    return FAIL(c, "%s: Illegal call sequence (the instance is in state %s)", function,
                 state_name(c->state));
}

static double target_of(const Values *v) { return v->mode == MODE_INVERT ? -v->u : v->u; }

static void compute_outputs(Values *v) {
    if (v->mode == MODE_HOLD || v->response == RESPONSE_INSTANT) {
        v->der_y = 0.0;
    } else {
        v->der_y = (target_of(v) - v->y) / v->T;
    }
    v->above = v->y > v->threshold ? fmi2True : fmi2False;
    if (v->y > v->threshold) {
        v->level = LEVEL_HIGH;
    } else if (v->y < -v->threshold) {
        v->level = LEVEL_LOW;
    } else {
        v->level = LEVEL_INSIDE;
    }
}

/* Start values of the model description; 0 when the label cannot be allocated. */
static int set_start_values(Values *v) {
    char *label = copy_string("rudder");
    if (label == NULL) {
        return 0;
    }
    free(v->label);
    memset(v, 0, sizeof *v);
    v->u = 0.0;
    v->T = 2.0;
    v->threshold = 0.1;
    v->oil_temperature = 313.15;
    v->y = 0.0;
    v->response = RESPONSE_LAG;
    v->mode = MODE_PASS;
    v->steps = 0;
    v->label = label;
    compute_outputs(v);
    return 1;
}

/* Whether a variable that can be set at all may be set in the current state. */
static int settable_now(const Instance *c, int input_or_tunable) {
    switch (c->state) {
    case INSTANTIATED:
    case INITIALIZATION_MODE: return 1;
    case STEP_COMPLETE: return input_or_tunable;
    default: return 0;
    }
}

static int gettable_now(const Instance *c) { return c->state != INSTANTIATED; }

/* ---------------------------------------------------------------------------------------- */
/* Common functions                                                                         */

const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }

const char *fmi2GetVersion(void) { return fmi2Version; }

fmi2Status fmi2SetDebugLogging(fmi2Component component, fmi2Boolean loggingOn,
                               size_t nCategories, const fmi2String categories[]) {
    Instance *c = instance_of(component);
    if (c == NULL) {
        return fmi2Error;
    }
    if (nCategories > 0) {
        /* The model description declares no log categories. */
        return FAIL(c, "fmi2SetDebugLogging: this FMU declares no log categories, \"%s\" is "
                        "unknown",
                     categories != NULL && categories[0] != NULL ? categories[0] : "(null)");
    }
    c->logging_on = loggingOn != fmi2False;
    return fmi2OK;
}

fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID,
                              fmi2String fmuResourceLocation,
                              const fmi2CallbackFunctions *functions, fmi2Boolean visible,
                              fmi2Boolean loggingOn) {
    Instance probe;
    Instance *c;
    (void)fmuResourceLocation;
    (void)visible;
    if (functions == NULL || functions->logger == NULL) {
        return NULL;
    }
    /* A stack instance to log through before there is a real one. */
    memset(&probe, 0, sizeof probe);
    probe.functions = *functions;
    probe.name = (char *)(instanceName != NULL ? instanceName : "");
    if (instanceName == NULL || instanceName[0] == '\0') {
        log_message(&probe, fmi2Error, "logStatusError",
                    "fmi2Instantiate: the instance name must not be empty");
        return NULL;
    }
    if (fmuType != fmi2CoSimulation) {
        log_message(&probe, fmi2Error, "logStatusError",
                    "fmi2Instantiate: only Co-Simulation is supported");
        return NULL;
    }
    if (fmuGUID == NULL || strcmp(fmuGUID, GUID) != 0) {
        log_message(&probe, fmi2Error, "logStatusError",
                    "fmi2Instantiate: GUID \"%s\" does not match the model description's " GUID,
                    fmuGUID != NULL ? fmuGUID : "(null)");
        return NULL;
    }
    c = calloc(1, sizeof *c);
    if (c == NULL) {
        log_message(&probe, fmi2Error, "logStatusError", "fmi2Instantiate: out of memory");
        return NULL;
    }
    c->name = copy_string(instanceName);
    if (c->name == NULL || !set_start_values(&c->v)) {
        log_message(&probe, fmi2Error, "logStatusError", "fmi2Instantiate: out of memory");
        free(c->name);
        free(c);
        return NULL;
    }
    c->magic = INSTANCE_MAGIC;
    c->functions = *functions;
    c->logging_on = loggingOn != fmi2False;
    c->state = INSTANTIATED;
    log_message(c, fmi2OK, "logEvents", "instantiated");
    return c;
}

static void release_state(SavedState *s);

void fmi2FreeInstance(fmi2Component component) {
    Instance *c = instance_of(component);
    if (c == NULL) {
        return;
    }
    /* fmi2FreeInstance frees all the memory of the instance, its FMU states too. */
    while (c->states != NULL) {
        release_state(c->states);
    }
    c->magic = 0;
    free(c->v.label);
    free(c->name);
    free(c);
}

fmi2Status fmi2SetupExperiment(fmi2Component component, fmi2Boolean toleranceDefined,
                               fmi2Real tolerance, fmi2Real startTime,
                               fmi2Boolean stopTimeDefined, fmi2Real stopTime) {
    Instance *c = instance_of(component);
    (void)toleranceDefined;
    (void)tolerance;
    if (c == NULL) {
        return fmi2Error;
    }
    if (c->state != INSTANTIATED) {
        return illegal_call(c, "fmi2SetupExperiment");
    }
    if (!isfinite(startTime)) {
        return FAIL(c, "fmi2SetupExperiment: the start time is not finite");
    }
    if (stopTimeDefined && !(stopTime >= startTime)) {
        return FAIL(c, "fmi2SetupExperiment: stop time %.17g is before start time %.17g",
                     stopTime, startTime);
    }
    c->v.start_time = startTime;
    c->v.time = startTime;
    c->v.stop_time_defined = stopTimeDefined != fmi2False;
    c->v.stop_time = stopTime;
    return fmi2OK;
}

fmi2Status fmi2EnterInitializationMode(fmi2Component component) {
    Instance *c = instance_of(component);
    if (c == NULL) {
        return fmi2Error;
    }
    if (c->state != INSTANTIATED) {
        return illegal_call(c, "fmi2EnterInitializationMode");
    }
    c->state = INITIALIZATION_MODE;
    return fmi2OK;
}

fmi2Status fmi2ExitInitializationMode(fmi2Component component) {
    Instance *c = instance_of(component);
    if (c == NULL) {
        return fmi2Error;
    }
    if (c->state != INITIALIZATION_MODE) {
        return illegal_call(c, "fmi2ExitInitializationMode");
    }
    c->v.time = c->v.start_time;
    compute_outputs(&c->v);
    c->state = STEP_COMPLETE;
    return fmi2OK;
}

fmi2Status fmi2Terminate(fmi2Component component) {
    Instance *c = instance_of(component);
    if (c == NULL) {
        return fmi2Error;
    }
    if (c->state != STEP_COMPLETE && c->state != STEP_FAILED) {
        return illegal_call(c, "fmi2Terminate");
    }
    c->state = TERMINATED;
    return fmi2OK;
}

fmi2Status fmi2Reset(fmi2Component component) {
    Instance *c = instance_of(component);
    if (c == NULL) {
        return fmi2Error;
    }
    if (!set_start_values(&c->v)) {
        return FAIL(c, "fmi2Reset: out of memory");
    }
    c->state = INSTANTIATED;
    return fmi2OK;
}

/* ---------------------------------------------------------------------------------------- */
/* Getting and setting variables                                                            */

static fmi2Status check_arrays(const Instance *c, const char *function,
                               const fmi2ValueReference vr[], size_t nvr, const void *values) {
    if (nvr > 0 && (vr == NULL || values == NULL)) {
        return FAIL(c, "%s: NULL value references or values for %zu variables", function, nvr);
    }
    return fmi2OK;
}

fmi2Status fmi2GetReal(fmi2Component component, const fmi2ValueReference vr[], size_t nvr,
                       fmi2Real value[]) {
    Instance *c = instance_of(component);
    size_t i;
    if (c == NULL) {
        return fmi2Error;
    }
    if (!gettable_now(c)) {
        return illegal_call(c, "fmi2GetReal");
    }
    if (check_arrays(c, "fmi2GetReal", vr, nvr, value) != fmi2OK) {
        return fmi2Error;
    }
    for (i = 0; i < nvr; i++) {
        if (vr[i] >= N_REAL) {
            return FAIL(c, "fmi2GetReal: no Real variable has value reference %u", vr[i]);
        }
    }
    for (i = 0; i < nvr; i++) {
        switch (vr[i]) {
        case VR_U: value[i] = c->v.u; break;
        case VR_T: value[i] = c->v.T; break;
        case VR_THRESHOLD: value[i] = c->v.threshold; break;
        case VR_OIL_TEMPERATURE: value[i] = c->v.oil_temperature; break;
        case VR_Y: value[i] = c->v.y; break;
        default: value[i] = c->v.der_y; break;
        }
    }
    return fmi2OK;
}

fmi2Status fmi2GetInteger(fmi2Component component, const fmi2ValueReference vr[], size_t nvr,
                          fmi2Integer value[]) {
    Instance *c = instance_of(component);
    size_t i;
    if (c == NULL) {
        return fmi2Error;
    }
    if (!gettable_now(c)) {
        return illegal_call(c, "fmi2GetInteger");
    }
    if (check_arrays(c, "fmi2GetInteger", vr, nvr, value) != fmi2OK) {
        return fmi2Error;
    }
    for (i = 0; i < nvr; i++) {
        if (vr[i] >= N_INTEGER) {
            return FAIL(c, "fmi2GetInteger: no Integer or Enumeration variable has value "
                            "reference %u",
                         vr[i]);
        }
    }
    for (i = 0; i < nvr; i++) {
        switch (vr[i]) {
        case VR_RESPONSE: value[i] = c->v.response; break;
        case VR_MODE: value[i] = c->v.mode; break;
        case VR_STEPS: value[i] = c->v.steps; break;
        default: value[i] = c->v.level; break;
        }
    }
    return fmi2OK;
}

fmi2Status fmi2GetBoolean(fmi2Component component, const fmi2ValueReference vr[], size_t nvr,
                          fmi2Boolean value[]) {
    Instance *c = instance_of(component);
    size_t i;
    if (c == NULL) {
        return fmi2Error;
    }
    if (!gettable_now(c)) {
        return illegal_call(c, "fmi2GetBoolean");
    }
    if (check_arrays(c, "fmi2GetBoolean", vr, nvr, value) != fmi2OK) {
        return fmi2Error;
    }
    for (i = 0; i < nvr; i++) {
        if (vr[i] >= N_BOOLEAN) {
            return FAIL(c, "fmi2GetBoolean: no Boolean variable has value reference %u", vr[i]);
        }
    }
    for (i = 0; i < nvr; i++) {
        value[i] = c->v.above;
    }
    return fmi2OK;
}

fmi2Status fmi2GetString(fmi2Component component, const fmi2ValueReference vr[], size_t nvr,
                         fmi2String value[]) {
    Instance *c = instance_of(component);
    size_t i;
    if (c == NULL) {
        return fmi2Error;
    }
    if (!gettable_now(c)) {
        return illegal_call(c, "fmi2GetString");
    }
    if (check_arrays(c, "fmi2GetString", vr, nvr, value) != fmi2OK) {
        return fmi2Error;
    }
    for (i = 0; i < nvr; i++) {
        if (vr[i] >= N_STRING) {
            return FAIL(c, "fmi2GetString: no String variable has value reference %u", vr[i]);
        }
    }
    /* label and its echo tag are the same text; it stays valid until label is set again. */
    for (i = 0; i < nvr; i++) {
        value[i] = c->v.label;
    }
    return fmi2OK;
}

fmi2Status fmi2SetReal(fmi2Component component, const fmi2ValueReference vr[], size_t nvr,
                       const fmi2Real value[]) {
    Instance *c = instance_of(component);
    size_t i;
    if (c == NULL) {
        return fmi2Error;
    }
    if (check_arrays(c, "fmi2SetReal", vr, nvr, value) != fmi2OK) {
        return fmi2Error;
    }
    /* Check every value first, so that a refused call changes nothing. */
    for (i = 0; i < nvr; i++) {
        const double x = value[i];
        int input_or_tunable = 0;
        switch (vr[i]) {
        case VR_U:
        case VR_THRESHOLD: input_or_tunable = 1; break;
        case VR_T:
        case VR_OIL_TEMPERATURE:
        case VR_Y: break;
        case VR_DER_Y:
            return FAIL(c, "fmi2SetReal: der_y (value reference %u) is calculated and cannot "
                            "be set",
                         vr[i]);
        default: return FAIL(c, "fmi2SetReal: no Real variable has value reference %u", vr[i]);
        }
        if (!settable_now(c, input_or_tunable)) {
            return FAIL(c, "fmi2SetReal: Illegal call sequence (value reference %u cannot be "
                            "set in state %s)",
                         vr[i], state_name(c->state));
        }
        if (!isfinite(x)) {
            return FAIL(c, "fmi2SetReal: value reference %u: %g is not finite", vr[i], x);
        }
        if (vr[i] == VR_T && !(x >= 1e-3)) {
            return FAIL(c, "fmi2SetReal: T = %.17g is below its min 0.001 s", x);
        }
        if (vr[i] == VR_THRESHOLD && x < 0.0) {
            return FAIL(c, "fmi2SetReal: threshold = %.17g is below its min 0", x);
        }
        if (vr[i] == VR_OIL_TEMPERATURE && !(x > 0.0)) {
            return FAIL(c, "fmi2SetReal: oil_temperature = %.17g K is not above 0 K", x);
        }
    }
    for (i = 0; i < nvr; i++) {
        switch (vr[i]) {
        case VR_U: c->v.u = value[i]; break;
        case VR_T: c->v.T = value[i]; break;
        case VR_THRESHOLD: c->v.threshold = value[i]; break;
        case VR_OIL_TEMPERATURE: c->v.oil_temperature = value[i]; break;
        default: c->v.y = value[i]; break;
        }
    }
    compute_outputs(&c->v);
    return fmi2OK;
}

fmi2Status fmi2SetInteger(fmi2Component component, const fmi2ValueReference vr[], size_t nvr,
                          const fmi2Integer value[]) {
    Instance *c = instance_of(component);
    size_t i;
    if (c == NULL) {
        return fmi2Error;
    }
    if (check_arrays(c, "fmi2SetInteger", vr, nvr, value) != fmi2OK) {
        return fmi2Error;
    }
    for (i = 0; i < nvr; i++) {
        const int x = value[i];
        switch (vr[i]) {
        case VR_RESPONSE:
            if (!settable_now(c, 0)) {
                return FAIL(c, "fmi2SetInteger: Illegal call sequence (response is a fixed "
                                "parameter, state %s)",
                             state_name(c->state));
            }
            if (x != RESPONSE_LAG && x != RESPONSE_INSTANT) {
                return FAIL(c, "fmi2SetInteger: %d is no item of Response (lag = 1, instant = "
                                "2)",
                             x);
            }
            break;
        case VR_MODE:
            if (!settable_now(c, 1)) {
                return FAIL(c, "fmi2SetInteger: Illegal call sequence (mode in state %s)",
                             state_name(c->state));
            }
            if (x != MODE_PASS && x != MODE_INVERT && x != MODE_HOLD) {
                return FAIL(c, "fmi2SetInteger: %d is no item of Mode (pass = 1, invert = 2, "
                                "hold = 3)",
                             x);
            }
            break;
        case VR_STEPS:
        case VR_LEVEL:
            return FAIL(c, "fmi2SetInteger: value reference %u is an output and cannot be set",
                         vr[i]);
        default:
            return FAIL(c, "fmi2SetInteger: no Integer or Enumeration variable has value "
                            "reference %u",
                         vr[i]);
        }
    }
    for (i = 0; i < nvr; i++) {
        if (vr[i] == VR_RESPONSE) {
            c->v.response = value[i];
        } else {
            c->v.mode = value[i];
        }
    }
    compute_outputs(&c->v);
    return fmi2OK;
}

fmi2Status fmi2SetBoolean(fmi2Component component, const fmi2ValueReference vr[], size_t nvr,
                          const fmi2Boolean value[]) {
    Instance *c = instance_of(component);
    size_t i;
    if (c == NULL) {
        return fmi2Error;
    }
    if (check_arrays(c, "fmi2SetBoolean", vr, nvr, value) != fmi2OK) {
        return fmi2Error;
    }
    /* The only Boolean is an output: no call with a variable can succeed. */
    for (i = 0; i < nvr; i++) {
        if (vr[i] == VR_ABOVE) {
            return FAIL(c, "fmi2SetBoolean: above (value reference %u) is an output and cannot "
                           "be set",
                        vr[i]);
        }
        if (vr[i] >= N_BOOLEAN) {
            return FAIL(c, "fmi2SetBoolean: no Boolean variable has value reference %u", vr[i]);
        }
    }
    return fmi2OK;
}

fmi2Status fmi2SetString(fmi2Component component, const fmi2ValueReference vr[], size_t nvr,
                         const fmi2String value[]) {
    Instance *c = instance_of(component);
    size_t i;
    char *label = NULL;
    if (c == NULL) {
        return fmi2Error;
    }
    if (check_arrays(c, "fmi2SetString", vr, nvr, value) != fmi2OK) {
        return fmi2Error;
    }
    for (i = 0; i < nvr; i++) {
        if (vr[i] == VR_TAG) {
            return FAIL(c, "fmi2SetString: tag (value reference %u) is an output and cannot be "
                            "set",
                         vr[i]);
        }
        if (vr[i] != VR_LABEL) {
            return FAIL(c, "fmi2SetString: no String variable has value reference %u", vr[i]);
        }
        if (!settable_now(c, 0)) {
            return FAIL(c, "fmi2SetString: Illegal call sequence (label is a fixed parameter, "
                            "state %s)",
                         state_name(c->state));
        }
        if (value[i] == NULL) {
            return FAIL(c, "fmi2SetString: label must not be NULL");
        }
    }
    if (nvr == 0) {
        return fmi2OK;
    }
    /* The last value wins, as if the values were set one after the other. */
    label = copy_string(value[nvr - 1]);
    if (label == NULL) {
        return FAIL(c, "fmi2SetString: out of memory");
    }
    free(c->v.label);
    c->v.label = label;
    compute_outputs(&c->v);
    return fmi2OK;
}

/* ---------------------------------------------------------------------------------------- */
/* FMU states                                                                               */

static SavedState *saved_of(fmi2FMUstate state) {
    SavedState *s = state;
    if (s == NULL || s->magic != STATE_MAGIC) {
        return NULL;
    }
    return s;
}

/* Records a new state with its instance, which frees it at the latest. */
static void adopt_state(Instance *c, SavedState *s) {
    s->magic = STATE_MAGIC;
    s->owner = c;
    s->previous = NULL;
    s->next = c->states;
    if (c->states != NULL) {
        c->states->previous = s;
    }
    c->states = s;
}

static void release_state(SavedState *s) {
    if (s->previous != NULL) {
        s->previous->next = s->next;
    } else {
        s->owner->states = s->next;
    }
    if (s->next != NULL) {
        s->next->previous = s->previous;
    }
    s->magic = 0;
    free(s->v.label);
    free(s);
}

/* Copies `from` into `to`, with a fresh copy of the label; 0 when out of memory. */
static int copy_values(Values *to, const Values *from) {
    char *label = copy_string(from->label);
    if (label == NULL) {
        return 0;
    }
    free(to->label);
    *to = *from;
    to->label = label;
    return 1;
}

fmi2Status fmi2GetFMUstate(fmi2Component component, fmi2FMUstate *state) {
    Instance *c = instance_of(component);
    SavedState *s;
    if (c == NULL) {
        return fmi2Error;
    }
    if (state == NULL) {
        return FAIL(c, "fmi2GetFMUstate: NULL state pointer");
    }
    if (*state != NULL) {
        s = saved_of(*state);
        if (s == NULL) {
            return FAIL(c, "fmi2GetFMUstate: the state to update is not one of this FMU's");
        }
        return copy_values(&s->v, &c->v) ? fmi2OK : FAIL(c, "fmi2GetFMUstate: out of memory");
    }
    s = calloc(1, sizeof *s);
    if (s == NULL || !copy_values(&s->v, &c->v)) {
        free(s);
        return FAIL(c, "fmi2GetFMUstate: out of memory");
    }
    adopt_state(c, s);
    *state = s;
    return fmi2OK;
}

fmi2Status fmi2SetFMUstate(fmi2Component component, fmi2FMUstate state) {
    Instance *c = instance_of(component);
    SavedState *s = saved_of(state);
    if (c == NULL) {
        return fmi2Error;
    }
    if (s == NULL) {
        return FAIL(c, "fmi2SetFMUstate: NULL or not a state of this FMU");
    }
    return copy_values(&c->v, &s->v) ? fmi2OK : FAIL(c, "fmi2SetFMUstate: out of memory");
}

fmi2Status fmi2FreeFMUstate(fmi2Component component, fmi2FMUstate *state) {
    Instance *c = instance_of(component);
    SavedState *s;
    if (c == NULL) {
        return fmi2Error;
    }
    if (state == NULL || *state == NULL) {
        return fmi2OK;
    }
    s = saved_of(*state);
    if (s == NULL) {
        return FAIL(c, "fmi2FreeFMUstate: not a state of this FMU");
    }
    release_state(s);
    *state = NULL;
    return fmi2OK;
}

/* Serialised layout: magic, the doubles, the ints, the label's length and bytes. */
#define N_DOUBLES 9
#define N_INTS 6

static size_t serialized_size(const Values *v) {
    return sizeof(uint32_t) + N_DOUBLES * sizeof(double) + N_INTS * sizeof(int32_t) +
           sizeof(uint32_t) + strlen(v->label);
}

static void fields(Values *v, double *doubles[N_DOUBLES], int *ints[N_INTS]) {
    doubles[0] = &v->u;
    doubles[1] = &v->T;
    doubles[2] = &v->threshold;
    doubles[3] = &v->oil_temperature;
    doubles[4] = &v->y;
    doubles[5] = &v->der_y;
    doubles[6] = &v->time;
    doubles[7] = &v->start_time;
    doubles[8] = &v->stop_time;
    ints[0] = &v->response;
    ints[1] = &v->mode;
    ints[2] = &v->steps;
    ints[3] = &v->level;
    ints[4] = &v->above;
    ints[5] = &v->stop_time_defined;
}

fmi2Status fmi2SerializedFMUstateSize(fmi2Component component, fmi2FMUstate state,
                                      size_t *size) {
    Instance *c = instance_of(component);
    SavedState *s = saved_of(state);
    if (c == NULL) {
        return fmi2Error;
    }
    if (s == NULL || size == NULL) {
        return FAIL(c, "fmi2SerializedFMUstateSize: NULL size or not a state of this FMU");
    }
    *size = serialized_size(&s->v);
    return fmi2OK;
}

fmi2Status fmi2SerializeFMUstate(fmi2Component component, fmi2FMUstate state,
                                 fmi2Byte serializedState[], size_t size) {
    Instance *c = instance_of(component);
    SavedState *s = saved_of(state);
    double *doubles[N_DOUBLES];
    int *ints[N_INTS];
    char *p = serializedState;
    uint32_t word;
    int i;
    if (c == NULL) {
        return fmi2Error;
    }
    if (s == NULL || serializedState == NULL) {
        return FAIL(c, "fmi2SerializeFMUstate: NULL buffer or not a state of this FMU");
    }
    if (size < serialized_size(&s->v)) {
        return FAIL(c, "fmi2SerializeFMUstate: %zu bytes are too few, it needs %zu", size,
                     serialized_size(&s->v));
    }
    fields(&s->v, doubles, ints);
    word = STATE_MAGIC;
    memcpy(p, &word, sizeof word);
    p += sizeof word;
    for (i = 0; i < N_DOUBLES; i++) {
        memcpy(p, doubles[i], sizeof(double));
        p += sizeof(double);
    }
    for (i = 0; i < N_INTS; i++) {
        int32_t x = *ints[i];
        memcpy(p, &x, sizeof x);
        p += sizeof x;
    }
    word = (uint32_t)strlen(s->v.label);
    memcpy(p, &word, sizeof word);
    p += sizeof word;
    memcpy(p, s->v.label, word);
    return fmi2OK;
}

fmi2Status fmi2DeSerializeFMUstate(fmi2Component component, const fmi2Byte serializedState[],
                                   size_t size, fmi2FMUstate *state) {
    Instance *c = instance_of(component);
    const char *p = serializedState;
    const size_t fixed = sizeof(uint32_t) + N_DOUBLES * sizeof(double) +
                         N_INTS * sizeof(int32_t) + sizeof(uint32_t);
    double *doubles[N_DOUBLES];
    int *ints[N_INTS];
    SavedState *s;
    Values v;
    uint32_t word;
    int i;
    if (c == NULL) {
        return fmi2Error;
    }
    if (serializedState == NULL || state == NULL) {
        return FAIL(c, "fmi2DeSerializeFMUstate: NULL argument");
    }
    if (*state != NULL && saved_of(*state) == NULL) {
        return FAIL(c, "fmi2DeSerializeFMUstate: the state to reuse is not one of this FMU's");
    }
    if (size < fixed) {
        return FAIL(c, "fmi2DeSerializeFMUstate: %zu bytes are too few", size);
    }
    memcpy(&word, p, sizeof word);
    if (word != STATE_MAGIC) {
        return FAIL(c, "fmi2DeSerializeFMUstate: not a serialised state of this FMU");
    }
    memcpy(&word, p + fixed - sizeof word, sizeof word);
    if (size != fixed + word) {
        return FAIL(c, "fmi2DeSerializeFMUstate: %zu bytes, expected %zu", size,
                    fixed + (size_t)word);
    }
    memset(&v, 0, sizeof v);
    fields(&v, doubles, ints);
    p += sizeof word;
    for (i = 0; i < N_DOUBLES; i++) {
        memcpy(doubles[i], p, sizeof(double));
        p += sizeof(double);
    }
    for (i = 0; i < N_INTS; i++) {
        int32_t x;
        memcpy(&x, p, sizeof x);
        *ints[i] = x;
        p += sizeof x;
    }
    p += sizeof word;
    v.label = calloc((size_t)word + 1, 1);
    if (v.label == NULL) {
        return FAIL(c, "fmi2DeSerializeFMUstate: out of memory");
    }
    memcpy(v.label, p, word);
    if (*state != NULL) {
        /* Reuse the state the caller hands in. */
        s = saved_of(*state);
        free(s->v.label);
        s->v = v;
        return fmi2OK;
    }
    s = calloc(1, sizeof *s);
    if (s == NULL) {
        free(v.label);
        return FAIL(c, "fmi2DeSerializeFMUstate: out of memory");
    }
    s->v = v;
    adopt_state(c, s);
    *state = s;
    return fmi2OK;
}

fmi2Status fmi2GetDirectionalDerivative(fmi2Component component,
                                        const fmi2ValueReference vUnknown_ref[], size_t nUnknown,
                                        const fmi2ValueReference vKnown_ref[], size_t nKnown,
                                        const fmi2Real dvKnown[], fmi2Real dvUnknown[]) {
    Instance *c = instance_of(component);
    (void)vUnknown_ref;
    (void)nUnknown;
    (void)vKnown_ref;
    (void)nKnown;
    (void)dvKnown;
    (void)dvUnknown;
    if (c == NULL) {
        return fmi2Error;
    }
    return FAIL(c, "fmi2GetDirectionalDerivative: not provided "
                    "(providesDirectionalDerivative=\"false\")");
}

/* ---------------------------------------------------------------------------------------- */
/* Model Exchange: not supported                                                            */

static fmi2Status model_exchange(fmi2Component component, const char *function) {
    Instance *c = instance_of(component);
    if (c == NULL) {
        return fmi2Error;
    }
    return FAIL(c, "%s: this FMU supports Co-Simulation only, not Model Exchange", function);
}

fmi2Status fmi2EnterEventMode(fmi2Component c) { return model_exchange(c, "fmi2EnterEventMode"); }

fmi2Status fmi2NewDiscreteStates(fmi2Component c, fmi2EventInfo *fmi2eventInfo) {
    (void)fmi2eventInfo;
    return model_exchange(c, "fmi2NewDiscreteStates");
}

fmi2Status fmi2EnterContinuousTimeMode(fmi2Component c) {
    return model_exchange(c, "fmi2EnterContinuousTimeMode");
}

fmi2Status fmi2CompletedIntegratorStep(fmi2Component c,
                                       fmi2Boolean noSetFMUStatePriorToCurrentPoint,
                                       fmi2Boolean *enterEventMode,
                                       fmi2Boolean *terminateSimulation) {
    (void)noSetFMUStatePriorToCurrentPoint;
    (void)enterEventMode;
    (void)terminateSimulation;
    return model_exchange(c, "fmi2CompletedIntegratorStep");
}

fmi2Status fmi2SetTime(fmi2Component c, fmi2Real time) {
    (void)time;
    return model_exchange(c, "fmi2SetTime");
}

fmi2Status fmi2SetContinuousStates(fmi2Component c, const fmi2Real x[], size_t nx) {
    (void)x;
    (void)nx;
    return model_exchange(c, "fmi2SetContinuousStates");
}

fmi2Status fmi2GetDerivatives(fmi2Component c, fmi2Real derivatives[], size_t nx) {
    (void)derivatives;
    (void)nx;
    return model_exchange(c, "fmi2GetDerivatives");
}

fmi2Status fmi2GetEventIndicators(fmi2Component c, fmi2Real eventIndicators[], size_t ni) {
    (void)eventIndicators;
    (void)ni;
    return model_exchange(c, "fmi2GetEventIndicators");
}

fmi2Status fmi2GetContinuousStates(fmi2Component c, fmi2Real x[], size_t nx) {
    (void)x;
    (void)nx;
    return model_exchange(c, "fmi2GetContinuousStates");
}

fmi2Status fmi2GetNominalsOfContinuousStates(fmi2Component c, fmi2Real x_nominal[], size_t nx) {
    (void)x_nominal;
    (void)nx;
    return model_exchange(c, "fmi2GetNominalsOfContinuousStates");
}

/* ---------------------------------------------------------------------------------------- */
/* Co-Simulation                                                                            */

fmi2Status fmi2SetRealInputDerivatives(fmi2Component component, const fmi2ValueReference vr[],
                                       size_t nvr, const fmi2Integer order[],
                                       const fmi2Real value[]) {
    Instance *c = instance_of(component);
    (void)vr;
    (void)nvr;
    (void)order;
    (void)value;
    if (c == NULL) {
        return fmi2Error;
    }
    return FAIL(c, "fmi2SetRealInputDerivatives: this FMU does not interpolate inputs "
                    "(canInterpolateInputs=\"false\")");
}

fmi2Status fmi2GetRealOutputDerivatives(fmi2Component component, const fmi2ValueReference vr[],
                                        size_t nvr, const fmi2Integer order[],
                                        fmi2Real value[]) {
    Instance *c = instance_of(component);
    (void)vr;
    (void)nvr;
    (void)order;
    (void)value;
    if (c == NULL) {
        return fmi2Error;
    }
    return FAIL(c, "fmi2GetRealOutputDerivatives: no output derivatives "
                    "(maxOutputDerivativeOrder=\"0\")");
}

fmi2Status fmi2DoStep(fmi2Component component, fmi2Real currentCommunicationPoint,
                      fmi2Real communicationStepSize,
                      fmi2Boolean noSetFMUStatePriorToCurrentPoint) {
    Instance *c = instance_of(component);
    const double t = currentCommunicationPoint;
    const double h = communicationStepSize;
    Values *v;
    (void)noSetFMUStatePriorToCurrentPoint;
    if (c == NULL) {
        return fmi2Error;
    }
    v = &c->v;
    if (c->state != STEP_COMPLETE) {
        return illegal_call(c, "fmi2DoStep");
    }
    if (!(h > 0.0) || !isfinite(h)) {
        return FAIL(c, "fmi2DoStep: the step size %.17g is not positive and finite", h);
    }
    if (!isfinite(t) || fabs(t - v->time) > 1e-9 * (1.0 + fabs(v->time))) {
        return FAIL(c, "fmi2DoStep: the communication point %.17g is not the FMU's time %.17g",
                     t, v->time);
    }
    if (v->stop_time_defined && t + h > v->stop_time + 1e-9 * (1.0 + fabs(v->stop_time))) {
        return FAIL(c, "fmi2DoStep: a step to %.17g passes the stop time %.17g", t + h,
                     v->stop_time);
    }
    if (v->mode != MODE_HOLD) {
        const double target = target_of(v);
        if (v->response == RESPONSE_INSTANT) {
            v->y = target;
        } else {
            const double a = 1.0 - exp(-h / v->T);
            v->y = v->y + a * (target - v->y);
        }
    }
    if (v->steps < 2147483647) {
        v->steps += 1;
    }
    v->time = t + h;
    compute_outputs(v);
    log_message(c, fmi2OK, "logEvents", "step to %.17g: y = %.17g", v->time, v->y);
    return fmi2OK;
}

fmi2Status fmi2CancelStep(fmi2Component component) {
    Instance *c = instance_of(component);
    if (c == NULL) {
        return fmi2Error;
    }
    return FAIL(c, "fmi2CancelStep: steps are never asynchronous, there is none to cancel");
}

fmi2Status fmi2GetStatus(fmi2Component component, const fmi2StatusKind s, fmi2Status *value) {
    Instance *c = instance_of(component);
    (void)s;
    (void)value;
    if (c == NULL) {
        return fmi2Error;
    }
    return FAIL(c, "fmi2GetStatus: no step is pending (fmi2DoStep never returns fmi2Pending)");
}

fmi2Status fmi2GetRealStatus(fmi2Component component, const fmi2StatusKind s, fmi2Real *value) {
    Instance *c = instance_of(component);
    if (c == NULL) {
        return fmi2Error;
    }
    if (s != fmi2LastSuccessfulTime || value == NULL) {
        return FAIL(c, "fmi2GetRealStatus: only fmi2LastSuccessfulTime is provided");
    }
    *value = c->v.time;
    return fmi2OK;
}

fmi2Status fmi2GetIntegerStatus(fmi2Component component, const fmi2StatusKind s,
                                fmi2Integer *value) {
    Instance *c = instance_of(component);
    (void)s;
    (void)value;
    if (c == NULL) {
        return fmi2Error;
    }
    return FAIL(c, "fmi2GetIntegerStatus: FMI 2.0 defines no Integer status");
}

fmi2Status fmi2GetBooleanStatus(fmi2Component component, const fmi2StatusKind s,
                                fmi2Boolean *value) {
    Instance *c = instance_of(component);
    if (c == NULL) {
        return fmi2Error;
    }
    if (s != fmi2Terminated || value == NULL) {
        return FAIL(c, "fmi2GetBooleanStatus: only fmi2Terminated is provided");
    }
    /* The FMU never asks to end the simulation. */
    *value = fmi2False;
    return fmi2OK;
}

fmi2Status fmi2GetStringStatus(fmi2Component component, const fmi2StatusKind s,
                               fmi2String *value) {
    Instance *c = instance_of(component);
    (void)s;
    (void)value;
    if (c == NULL) {
        return fmi2Error;
    }
    return FAIL(c, "fmi2GetStringStatus: no step is pending, so there is no status text");
}
