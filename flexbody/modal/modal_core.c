/* The modal model container: allocation, node lookup, node subsets. */
#include <stdlib.h>
#include <string.h>

#include "flexbody/modal.h"

fbModal *fb_modal_alloc(size_t nrigid, size_t nmode, size_t nnode, fbError *err) {
  fbModal *m = calloc(1, sizeof *m);
  size_t nt = nrigid + nmode;
  if (m) {
    m->nrigid = nrigid;
    m->nmode = nmode;
    m->nnode = nnode;
    m->freq_hz = calloc(nt + 1, sizeof *m->freq_hz);
    m->zeta = calloc(nt + 1, sizeof *m->zeta);
    m->node_id = calloc(nnode + 1, sizeof *m->node_id);
    m->xyz = calloc(3 * nnode + 1, sizeof *m->xyz);
    m->phi = calloc(6 * nnode * nt + 1, sizeof *m->phi);
    m->desc = calloc(nt + 1, sizeof *m->desc);
  }
  if (!m || !m->freq_hz || !m->zeta || !m->node_id || !m->xyz || !m->phi || !m->desc) {
    fb_modal_free(m);
    fb_error_set(err, FB_ERR_NOMEM, "out of memory for a modal model of %zu modes x %zu nodes", nt,
                 nnode);
    return NULL;
  }
  return m;
}

void fb_modal_free(fbModal *m) {
  if (!m) return;
  free(m->freq_hz);
  free(m->zeta);
  free(m->node_id);
  free(m->xyz);
  free(m->phi);
  free(m->desc);
  free(m);
}

long fb_modal_node_index(const fbModal *m, int id) {
  for (size_t k = 0; k < m->nnode; k++)
    if (m->node_id[k] == id) return (long)k;
  return -1;
}

void fb_modal_copy_props(fbModal *dst, const fbModal *src) {
  dst->mass = src->mass;
  dst->ortho_mass = src->ortho_mass;
  dst->ortho_stiff = src->ortho_stiff;
  dst->rigid_coupling = src->rigid_coupling;
  dst->checksum = src->checksum;
  memcpy(dst->method, src->method, sizeof dst->method);
}

fbStatus fb_modal_subset(const fbModal *m, const int *ids, size_t n, fbModal **out, fbError *err) {
  *out = NULL;
  fbModal *s = fb_modal_alloc(m->nrigid, m->nmode, n, err);
  if (!s) return err->status;
  size_t nt = m->nrigid + m->nmode;
  memcpy(s->freq_hz, m->freq_hz, nt * sizeof *s->freq_hz);
  memcpy(s->zeta, m->zeta, nt * sizeof *s->zeta);
  s->nresidual = m->nresidual;
  fb_modal_copy_props(s, m);
  memcpy(s->desc, m->desc, nt * sizeof *s->desc);
  for (size_t k = 0; k < n; k++) {
    long i = fb_modal_node_index(m, ids[k]);
    if (i < 0) {
      fb_modal_free(s);
      return fb_error_set(err, FB_ERR_INPUT, "node %d has no mode shape in the modal model",
                          ids[k]);
    }
    s->node_id[k] = ids[k];
    memcpy(&s->xyz[3 * k], &m->xyz[3 * (size_t)i], 3 * sizeof(double));
    for (size_t j = 0; j < nt; j++)
      memcpy(&s->phi[(j * n + k) * 6], &m->phi[(j * m->nnode + (size_t)i) * 6], 6 * sizeof(double));
  }
  *out = s;
  return FB_OK;
}
