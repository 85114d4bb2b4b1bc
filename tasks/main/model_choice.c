/* model_choice.c -- the table of thesis 7.1/7.2 (model_choice.h). */
#include "tasks/main/model_choice.h"

static MainModel dm_choice(const ModelChoiceIn *in)
{
    switch (in->state) {
    case STATE_CHECK_WORKSPACE: /* 7.1: model 2 is cancelled, model 1 started for the move */
    case STATE_MOVING:
    case STATE_STOPPING:
        return MODEL_DM1;
    case STATE_REF_CHANGE:
    case STATE_JOGGING:
        return in->jog_speed > in->switchspeed ? MODEL_DM1 : MODEL_DM2;
    case STATE_WAIT:
    case STATE_ERROR:
    default:
        return in->at_home ? MODEL_NONE : MODEL_DM2;
    }
}

MainModel model_choice(const ModelChoiceIn *in)
{
    switch (in->ff) {
    case MODEL_FF_PARAM:
        return MODEL_PARAM;
    case MODEL_FF_EXACT:
        return MODEL_EXACT;
    case MODEL_FF_DM: {
        MainModel m = dm_choice(in);
        return (m != MODEL_NONE && !in->dm_ok) ? MODEL_EXACT : m;
    }
    case MODEL_FF_NONE:
    default:
        return MODEL_NONE;
    }
}
