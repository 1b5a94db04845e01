/* modelfile.h - model files: topology plus optional parameter lines.
 *
 *   # comment
 *   name paper15
 *   segment thigh 13.416
 *   connection seat thigh          # K1, C1
 *   connection backrest spine
 *   connection seat pelvis z       # along z alone: K3[z,z], C3[z,z]
 *   loss 3                         # connection 3 gets a loss factor eta3
 *   sensor stht_z 12.0 0.2         # a sensor resonance on one channel
 *   seatmass 6.5                   # a mass fixed to the seat: m.seat
 *   rotation 6 pitch               # the `to` segment of connection 6
 *                                  # pitches (or: roll) about its joint:
 *                                  # Kr6[pitch] Cr6[pitch] I.head[pitch]
 *                                  # h.head h.sensor
 *   sensor height 0.05             # h.sensor: the head sensor's height
 *   sensor tilt on                 # count the tilted sensor's g theta
 *   head head
 *   force 1                        # connections whose force APMS measures
 *   K1[z,z] 5e4 free 0 1e6         # any parameter-file line
 *
 * Connections are numbered in the order they appear. */
#ifndef BIODYN_MODELFILE_H
#define BIODYN_MODELFILE_H

#include <stdio.h>

#include "model.h"

/* Reads a model file into *m (replacing it only on success).  Errors say
 * "FILE:LINE: message". */
int modelfile_read(model *m, const char *path, bd_error *err);

/* Writes m, topology and every parameter, to fp (the text of a model
 * file). */
void modelfile_print(const model *m, FILE *fp);

/* Writes m, topology and every parameter, atomically. */
int modelfile_write(const model *m, const char *path, bd_error *err);

#endif
