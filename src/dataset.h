/* dataset.h - a named data set: a table as read, the points left out of
 * fits (a mask) and the frequency range fitted.
 *
 * Commands fit, evaluate and count the set's view (dataset_view): the
 * table without its masked points and without the rows outside the
 * range.  A masked point is one value of one channel at one frequency,
 * with its sd and phase.  A row whose every measured value is masked
 * leaves the view too, so that the resolved constraint's frequency
 * spacing (fitmap_stable.c) widens there: no channel measures the
 * response at that frequency any more.  A point masked in some channels
 * only keeps its row, and the spacing, since the others still sample
 * the same modes there. */
#ifndef BIODYN_DATASET_H
#define BIODYN_DATASET_H

#include <stddef.h>

#include "status.h"
#include "table.h"

#define DATASET_NAME_MAX 32

typedef struct dataset {
	char name[DATASET_NAME_MAX];
	table *raw;		/* as read; owned */
	unsigned char *mask[CH_COUNT];	/* 1 = left out; NULL: none */
	double lo, hi;		/* range fitted, Hz: [0, inf] for all */
	double jstar[CH_COUNT];	/* its J_i* while another set is current */
} dataset;

/* A new set named name holding t (which it owns from then on), with no
 * mask and the whole range; NULL when out of memory (t is not freed). */
dataset *dataset_alloc(const char *name, table *t);
void dataset_free(dataset *d);

/* Whether name is a data set name: 1 to DATASET_NAME_MAX - 1 letters,
 * digits, _ and -, starting with a letter. */
int dataset_name_ok(const char *name);

/* A name for the data of the file at path: its base name without the
 * extension, each other character turned into _, after a "d" when it
 * does not start with a letter. */
void dataset_name_from_path(const char *path, char *buf, size_t size);

/* The row of frequency f (within a relative 1e-9), or -1. */
int dataset_find_row(const dataset *d, double f);

/* Masks (on 1) or unmasks (on 0) the point of channel ch in row k, or
 * every channel's when ch < 0.  Fails with BD_ERR_INVAL, d unchanged,
 * when ch is not a column of the table or has no value there (for ch <
 * 0: no channel has one); BD_ERR_NOMEM likewise. */
int dataset_mask(dataset *d, int k, int ch, int on, bd_error *err);
/* Clears the whole mask. */
void dataset_unmask_all(dataset *d);
/* Whether the point of channel ch in row k is masked. */
int dataset_masked(const dataset *d, int k, int ch);
/* How many points are masked. */
int dataset_mask_count(const dataset *d);
/* Whether row k lies in the range. */
int dataset_in_range(const dataset *d, int k);
/* Whether the set leaves anything out (a mask or a range). */
int dataset_trimmed(const dataset *d);

/* The view of d (above) into *out, a new table carrying raw's path.
 * Fails with BD_ERR_NODATA when nothing is left, or BD_ERR_NOMEM, with
 * *out untouched. */
int dataset_view(const dataset *d, table **out, bd_error *err);

#endif
