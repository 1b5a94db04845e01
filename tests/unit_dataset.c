/* unit_dataset.c - data set names, the mask and the range, and the view
 * that fits see. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "dataset.h"
#include "tap.h"

/* A table of n rows at 1, 2, ... Hz with stht_z (with sd) and apms_z. */
static table *
make(int n)
{
	table *t = table_alloc(n);
	int k;

	table_add_column(t, CH_STHT_Z, 1);
	table_add_column(t, CH_APMS_Z, 0);
	for (k = 0; k < n; k++) {
		t->freq[k] = k + 1;
		t->val[CH_STHT_Z][k] = 1.0 + k;
		t->sd[CH_STHT_Z][k] = 0.1;
		t->val[CH_APMS_Z][k] = 10.0 + k;
	}
	t->val[CH_APMS_Z][4] = NAN;	/* row 5 Hz: stht_z alone */
	return t;
}

int
main(void)
{
	char name[DATASET_NAME_MAX];
	dataset *d = dataset_alloc("s1", make(6));
	table *v = NULL;
	bd_error err;

	tap_ok(dataset_name_ok("s1") && dataset_name_ok("Sub-3_b") &&
	    !dataset_name_ok("1x") && !dataset_name_ok("") &&
	    !dataset_name_ok("a.b") && !dataset_name_ok("a=b") &&
	    !dataset_name_ok("abcdefghijklmnopqrstuvwxyz0123456"),
	    "names: a letter, then letters, digits, _ and -");
	dataset_name_from_path("/x/y/subject 1.txt", name, sizeof name);
	tap_ok(strcmp(name, "subject_1") == 0, "name from a path: %s", name);
	dataset_name_from_path("2.txt", name, sizeof name);
	tap_ok(strcmp(name, "d2") == 0 && dataset_name_ok(name),
	    "name from a path starting with a digit: %s", name);

	tap_ok(dataset_find_row(d, 3.0) == 2 && dataset_find_row(d, 3.5) < 0,
	    "rows found by frequency");
	tap_ok(dataset_mask(d, 4, CH_APMS_Z, 1, &err) == BD_ERR_INVAL &&
	    dataset_mask_count(d) == 0, "a missing value cannot be masked");
	tap_ok(dataset_mask(d, 1, CH_STHT_Z, 1, &err) == BD_OK &&
	    dataset_mask_count(d) == 1, "one point masked");
	tap_ok(dataset_view(d, &v, &err) == BD_OK && v->n == 6 &&
	    isnan(v->val[CH_STHT_Z][1]) && isnan(v->sd[CH_STHT_Z][1]) &&
	    v->val[CH_APMS_Z][1] == 11.0 && table_count(v, CH_STHT_Z) == 5,
	    "the view: the masked point missing, its row kept");
	tap_close(v->sd[CH_STHT_Z][0], 0.1, 0.0, "a kept point's sd as read");
	table_free(v);
	/* 5 Hz: stht_z is its only value; masked, the row goes */
	tap_ok(dataset_mask(d, 4, -1, 1, &err) == BD_OK &&
	    dataset_view(d, &v, &err) == BD_OK && v->n == 5 &&
	    v->freq[4] == 6.0, "a row masked in every channel leaves");
	table_free(v);
	d->lo = 2.0;
	d->hi = 4.0;
	tap_ok(dataset_view(d, &v, &err) == BD_OK && v->n == 3 &&
	    v->freq[0] == 2.0 && v->freq[2] == 4.0 &&
	    isnan(v->val[CH_STHT_Z][0]), "the range keeps its rows");
	table_free(v);
	v = NULL;
	d->lo = 7.0;
	d->hi = INFINITY;
	tap_ok(dataset_view(d, &v, &err) == BD_ERR_NODATA && v == NULL,
	    "a range with nothing in it is refused");
	d->lo = 0.0;
	dataset_unmask_all(d);
	tap_ok(!dataset_trimmed(d) && dataset_view(d, &v, &err) == BD_OK &&
	    v->n == 6 && v->val[CH_STHT_Z][1] == 2.0, "unmask all");
	table_free(v);
	dataset_free(d);
	return tap_done();
}
