/* Replays files through LLVMFuzzerTestOneInput without libFuzzer, so the fuzz corpus (and the
 * bundled vehicles/ and scenarios/) runs under ctest with any compiler. Arguments are files or
 * folders; a folder contributes its regular files (not those starting with '.'), in name
 * order. A missing folder is skipped with a note, so an empty corpus passes. */
#include <dirent.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static int replay_file(const char *path) {
  FILE *f = fopen(path, "rb");
  if (!f) {
    fprintf(stderr, "%s: cannot open\n", path);
    return 1;
  }
  size_t cap = 1 << 16, n = 0;
  unsigned char *buf = malloc(cap);
  while (buf) {
    n += fread(buf + n, 1, cap - n, f);
    if (n < cap) break;
    unsigned char *b = realloc(buf, cap * 2);
    if (!b) free(buf);
    buf = b;
    cap *= 2;
  }
  fclose(f);
  if (!buf) return 1;
  LLVMFuzzerTestOneInput(buf, n);
  free(buf);
  return 0;
}

static int is_regular(const char *dir, const char *name) {
  char path[4096];
  struct stat st;
  snprintf(path, sizeof path, "%s/%s", dir, name);
  return name[0] != '.' && stat(path, &st) == 0 && S_ISREG(st.st_mode);
}

static int cmp_str(const void *a, const void *b) {
  return strcmp(*(char *const *)a, *(char *const *)b);
}

/* Replay the regular files of a folder in name order; returns the number of failures. */
static int replay_dir(const char *dir, int *count) {
  DIR *d = opendir(dir);
  if (!d) return 1;
  char **names = NULL;
  size_t nn = 0, cap = 0;
  struct dirent *e;
  while ((e = readdir(d))) {
    if (!is_regular(dir, e->d_name)) continue;
    if (nn == cap) {
      cap = cap ? 2 * cap : 64;
      char **p = realloc(names, cap * sizeof *p);
      if (!p) break;
      names = p;
    }
    names[nn] = malloc(strlen(dir) + strlen(e->d_name) + 2);
    if (!names[nn]) break;
    sprintf(names[nn++], "%s/%s", dir, e->d_name);
  }
  closedir(d);
  if (nn) qsort(names, nn, sizeof *names, cmp_str);
  int bad = 0;
  for (size_t i = 0; i < nn; i++) {
    bad += replay_file(names[i]);
    (*count)++;
    free(names[i]);
  }
  free(names);
  return bad;
}

int main(int argc, char **argv) {
  int bad = 0, count = 0;
  for (int i = 1; i < argc; i++) {
    struct stat st;
    if (stat(argv[i], &st) != 0) {
      printf("%s: not present, skipped\n", argv[i]);
    } else if (S_ISDIR(st.st_mode)) {
      bad += replay_dir(argv[i], &count);
    } else {
      bad += replay_file(argv[i]);
      count++;
    }
  }
  printf("replayed %d files, %d unreadable\n", count, bad);
  return bad ? 1 : 0;
}
