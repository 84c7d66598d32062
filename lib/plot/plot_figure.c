/*
 * The figure (plot.h): the blocks given, sorted into records (psd, peaks,
 * matches, predictions), and the notes of what the last picture left out.
 * Below the panels: they add their notes here (rail_plot_note_add), and
 * plot.c builds the model from the records.
 */
#include "plot.h"
#include "plot_private.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

rail_figure *
rail_figure_new(void)
{
	return rail_calloc(1, sizeof(rail_figure));
}

void
rail_figure_free(rail_figure *f)
{
	size_t i;

	if (f == NULL)
		return;
	for (i = 0; i < f->nb; i++) {
		rail_block_free(f->b[i]);
		free(f->src[i]);
	}
	for (i = 0; i < f->nr; i++)
		free(f->r[i].name);
	for (i = 0; i < f->nnote; i++)
		free(f->note[i]);
	free(f->note);
	free(f->note_src);
	free(f->src);
	free(f->b);
	free(f->r);
	free(f);
}

static struct rec *
find_rec(rail_figure *f, const char *name)
{
	struct rec *r;
	size_t i;

	for (i = 0; i < f->nr; i++)
		if (strcmp(f->r[i].name, name) == 0)
			return &f->r[i];
	if ((r = rail_realloc(f->r, (f->nr + 1) * sizeof *r)) == NULL)
		return NULL;
	f->r = r;
	r = &f->r[f->nr];
	memset(r, 0, sizeof *r);
	if ((r->name = rail_strdup(name)) == NULL)
		return NULL;
	f->nr++;
	return r;
}

int
rail_figure_add(rail_figure *f, rail_block *b)
{
	return rail_figure_add_from(f, b, NULL);
}

int
rail_figure_add_from(rail_figure *f, rail_block *b, const char *source)
{
	const char *t = rail_block_table(b);
	rail_block **nb;
	char **ns, *sc = NULL;
	struct rec *r;

	if ((nb = rail_realloc(f->b, (f->nb + 1) * sizeof *nb)) != NULL)
		f->b = nb;
	if ((ns = rail_realloc(f->src, (f->nb + 1) * sizeof *ns)) != NULL)
		f->src = ns;
	if (nb == NULL || ns == NULL ||
	    (source != NULL && (sc = rail_strdup(source)) == NULL)) {
		rail_block_free(b);
		return -1;
	}
	f->src[f->nb] = sc;
	f->b[f->nb++] = b;
	if (strcmp(t, "psd") != 0 && strcmp(t, "peaks") != 0 &&
	    strcmp(t, "matches") != 0 && strcmp(t, "predictions") != 0)
		return 0;
	if ((r = find_rec(f, rail_block_record(b))) == NULL)
		return -1;
	if (strcmp(t, "psd") == 0)
		r->psd = b;
	else if (strcmp(t, "peaks") == 0)
		r->peaks = b;
	else if (strcmp(t, "matches") == 0)
		r->matches = b;
	else
		r->pred = b;
	return 0;
}

size_t
rail_figure_nrecords(const rail_figure *f)
{
	size_t i, n = 0;

	for (i = 0; i < f->nr; i++)
		n += f->r[i].psd != NULL;
	return n;
}

size_t
rail_figure_nblocks(const rail_figure *f)
{
	return f->nb;
}

int
rail_figure_input_error(const rail_figure *f)
{
	return f->input_err;
}

size_t
rail_figure_nnotes(const rail_figure *f)
{
	return f->nnote;
}

const char *
rail_figure_note(const rail_figure *f, size_t i, const char **source)
{
	if (i >= f->nnote) {
		*source = NULL;
		return NULL;
	}
	*source = f->note_src[i];
	return f->note[i];
}

void
rail_plot_notes_clear(rail_figure *f)
{
	size_t i;

	for (i = 0; i < f->nnote; i++)
		free(f->note[i]);
	free(f->note);
	free(f->note_src);
	f->note = NULL;
	f->note_src = NULL;
	f->nnote = 0;
}

/* A note about block i; -1 (out of memory) with a message. */
int
rail_plot_note_add(rail_figure *f, size_t i, const char *fmt, ...)
{
	va_list ap;
	char buf[512], **n, *s;
	const char **ns;

	va_start(ap, fmt);
	vsnprintf(buf, sizeof buf, fmt, ap);
	va_end(ap);
	if ((n = rail_realloc(f->note, (f->nnote + 1) * sizeof *n)) != NULL)
		f->note = n;
	if ((ns = rail_realloc(f->note_src, (f->nnote + 1) * sizeof *ns)) !=
	    NULL)
		f->note_src = ns;
	if (n == NULL || ns == NULL || (s = rail_strdup(buf)) == NULL)
		return -1;
	f->note[f->nnote] = s;
	f->note_src[f->nnote++] = f->src[i];
	return 0;
}
