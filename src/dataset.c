/* dataset.c - named data sets: mask, range and the view fits see. */
#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dataset.h"

dataset *
dataset_alloc(const char *name, table *t)
{
	dataset *d = calloc(1, sizeof *d);

	if (d == NULL)
		return NULL;
	snprintf(d->name, sizeof d->name, "%s", name);
	d->raw = t;
	d->lo = 0.0;
	d->hi = INFINITY;
	return d;
}

void
dataset_free(dataset *d)
{
	int ch;

	if (d == NULL)
		return;
	for (ch = 0; ch < CH_COUNT; ch++)
		free(d->mask[ch]);
	table_free(d->raw);
	free(d);
}

int
dataset_name_ok(const char *name)
{
	size_t i, n = strlen(name);

	if (n == 0 || n >= DATASET_NAME_MAX || !isalpha((unsigned char)name[0]))
		return 0;
	for (i = 0; i < n; i++)
		if (!isalnum((unsigned char)name[i]) && name[i] != '_' &&
		    name[i] != '-')
			return 0;
	return 1;
}

void
dataset_name_from_path(const char *path, char *buf, size_t size)
{
	const char *b = strrchr(path, '/'), *dot;
	size_t n, i, o = 0;

	b = b != NULL ? b + 1 : path;
	dot = strrchr(b, '.');
	n = dot != NULL && dot != b ? (size_t)(dot - b) : strlen(b);
	if (size == 0)
		return;
	if (size > DATASET_NAME_MAX)
		size = DATASET_NAME_MAX;
	if (n == 0 || !isalpha((unsigned char)b[0]))
		buf[o++] = 'd';
	for (i = 0; i < n && o + 1 < size; i++)
		buf[o++] = isalnum((unsigned char)b[i]) || b[i] == '-' ?
		    b[i] : '_';
	buf[o] = '\0';
}

int
dataset_find_row(const dataset *d, double f)
{
	int k;

	for (k = 0; k < d->raw->n; k++)
		if (fabs(d->raw->freq[k] - f) <= 1e-9 * fabs(f))
			return k;
	return -1;
}

/* Whether channel ch has a value in row k. */
static int
measured(const table *t, int k, int ch)
{
	return t->val[ch] != NULL && !isnan(t->val[ch][k]);
}

int
dataset_mask(dataset *d, int k, int ch, int on, bd_error *err)
{
	const table *t = d->raw;
	int c, any = 0;

	if (ch >= 0 && t->val[ch] == NULL)
		return bd_fail(err, BD_ERR_INVAL, "%s has no %s column",
		    d->name, channel_name(ch));
	for (c = 0; c < CH_COUNT; c++)
		if ((ch < 0 || c == ch) && measured(t, k, c)) {
			any = 1;
			if (on && d->mask[c] == NULL &&
			    (d->mask[c] = calloc((size_t)t->n, 1)) == NULL)
				return bd_fail(err, BD_ERR_NOMEM,
				    "out of memory");
		}
	if (!any)
		return bd_fail(err, BD_ERR_INVAL, "%s has no value %s%s at %g "
		    "Hz", d->name, ch >= 0 ? "of " : "", ch >= 0 ?
		    channel_name(ch) : "", t->freq[k]);
	for (c = 0; c < CH_COUNT; c++)
		if ((ch < 0 || c == ch) && measured(t, k, c) &&
		    d->mask[c] != NULL)
			d->mask[c][k] = (unsigned char)(on != 0);
	return BD_OK;
}

void
dataset_unmask_all(dataset *d)
{
	int ch;

	for (ch = 0; ch < CH_COUNT; ch++) {
		free(d->mask[ch]);
		d->mask[ch] = NULL;
	}
}

int
dataset_masked(const dataset *d, int k, int ch)
{
	return d->mask[ch] != NULL && d->mask[ch][k];
}

int
dataset_mask_count(const dataset *d)
{
	int ch, k, n = 0;

	for (ch = 0; ch < CH_COUNT; ch++)
		for (k = 0; d->mask[ch] != NULL && k < d->raw->n; k++)
			n += d->mask[ch][k];
	return n;
}

int
dataset_in_range(const dataset *d, int k)
{
	return d->raw->freq[k] >= d->lo && d->raw->freq[k] <= d->hi;
}

int
dataset_trimmed(const dataset *d)
{
	return d->lo > 0.0 || d->hi < INFINITY || dataset_mask_count(d) > 0;
}

/* Whether row k stays in the view: in range, and not a row whose every
 * measured value is masked (a row measured nowhere stays, as read). */
static int
kept(const dataset *d, int k)
{
	int ch, values = 0, masked = 0;

	if (!dataset_in_range(d, k))
		return 0;
	for (ch = 0; ch < CH_COUNT; ch++)
		if (measured(d->raw, k, ch)) {
			values++;
			masked += dataset_masked(d, k, ch);
		}
	return values == 0 || masked < values;
}

/* Copies column a of the raw table into b for the kept rows, with the
 * masked points of channel ch missing. */
static void
copy_column(const dataset *d, int ch, const double *a, double *b)
{
	int k, o = 0;

	for (k = 0; k < d->raw->n; k++)
		if (kept(d, k))
			b[o++] = dataset_masked(d, k, ch) ? NAN : a[k];
}

int
dataset_view(const dataset *d, table **out, bd_error *err)
{
	const table *r = d->raw;
	table *t;
	int ch, k, n = 0, o = 0;

	for (k = 0; k < r->n; k++)
		n += kept(d, k);
	if (n == 0)
		return bd_fail(err, BD_ERR_NODATA, "%s: the range and mask "
		    "leave no frequency to fit", d->name);
	if ((t = table_alloc(n)) == NULL ||
	    (r->path != NULL && (t->path = strdup(r->path)) == NULL))
		goto nomem;
	for (k = 0; k < r->n; k++)
		if (kept(d, k))
			t->freq[o++] = r->freq[k];
	for (ch = 0; ch < CH_COUNT; ch++) {
		if (r->val[ch] != NULL &&
		    table_add_column(t, ch, r->sd[ch] != NULL) != BD_OK)
			goto nomem;
		if (r->ph[ch] != NULL &&
		    table_add_phase(t, ch, r->ph_sd[ch] != NULL) != BD_OK)
			goto nomem;
		if (r->val[ch] != NULL)
			copy_column(d, ch, r->val[ch], t->val[ch]);
		if (r->sd[ch] != NULL)
			copy_column(d, ch, r->sd[ch], t->sd[ch]);
		if (r->ph[ch] != NULL)
			copy_column(d, ch, r->ph[ch], t->ph[ch]);
		if (r->ph_sd[ch] != NULL)
			copy_column(d, ch, r->ph_sd[ch], t->ph_sd[ch]);
	}
	*out = t;
	return BD_OK;
nomem:
	table_free(t);
	return bd_fail(err, BD_ERR_NOMEM, "out of memory");
}
