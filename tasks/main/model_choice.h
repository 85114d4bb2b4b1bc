/* model_choice.h -- which feed-forward source is in force (thesis 7.1, 7.2): with the
 * dynamic models chosen, dynamic model 1 while moving and while jogging above switchspeed,
 * dynamic model 2 at rest away from home and while jogging at or below switchspeed, none at
 * home; the exact model or the drive's parameter feed-forward when chosen instead. */
#ifndef MODEL_CHOICE_H
#define MODEL_CHOICE_H

#include "tasks/main/main1_interface.h"

typedef struct ModelChoiceIn {
    int ff;              /* ModelFfSource: what the operator chose */
    MainState state;
    int at_home;         /* the set pose is the home pose */
    double jog_speed;    /* |target jog speed| of the jog in force (m/s or rad/s) */
    double switchspeed;
    int dm_ok;           /* the dynamic models run and did not diverge */
} ModelChoiceIn;

/* Pure: the model for these conditions. A diverged or missing dynamic model falls back to
 * the exact model (the closed form in class #1 needs no state of its own). */
MainModel model_choice(const ModelChoiceIn *in);

#endif
