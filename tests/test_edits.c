/* feedcov: edits.json (feedcov/edits.h): the page's format parsed, every malformed entry
 * refused naming its key, the edits applied only to the file and segmentation they were made
 * on, the file's identity and the segmentation's digest against zlib's CRC-32 check values.
 * GPL-3.0-or-later. */
#define _GNU_SOURCE
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "feedcov/edits.h"
#include "testutil.h"

static const char GOOD[] =
    "{\"feedcov_edits\": 1, \"images\": [\n"
    " {\"name\": \"rice.jpg\", \"bytes\": 190609, \"crc32\": \"47fe5c33\", \"particles\": 5,\n"
    "  \"segmentation\": \"61B17AE3\", \"edits\": [{\"action\": \"reject\", \"particle\": 4},\n"
    "  {\"action\": \"reject\", \"particle\": 2}, {\"action\": \"reject\", \"particle\": 4}]},\n"
    " {\"name\": \"other.png\", \"bytes\": 10, \"crc32\": \"00000001\", \"particles\": 0,\n"
    "  \"segmentation\": \"00000000\", \"edits\": []}]}";

static fc_edits *parse(const char *text, fc_status *st, fc_error *err)
{
    fc_edits *e = NULL;
    *st = fc_edits_parse(text, strlen(text), "e.json", &e, err);
    return e;
}

static fc_edits_identity rice(void)
{
    fc_edits_identity id;
    memset(&id, 0, sizeof id);
    snprintf(id.name, sizeof id.name, "rice.jpg");
    id.bytes = 190609;
    id.crc32 = 0x47fe5c33u;
    id.particles = 5;
    id.segmentation = 0x61b17ae3u;
    return id;
}

static void test_apply_rejects_the_listed_particles_once(void)
{
    fc_status st;
    fc_error err = {{0}};
    fc_edits *e = parse(GOOD, &st, &err);
    CHECK(st == FC_OK && fc_edits_image_count(e) == 2, "the page's format parses: %d '%s'", (int)st,
          err.msg);
    fc_edits_identity id = rice();
    unsigned char keep[5];
    size_t rej = 99;
    st = fc_edits_apply(e, &id, keep, &rej, &err);
    CHECK(st == FC_OK && rej == 2 && keep[0] && !keep[1] && keep[2] && !keep[3] && keep[4],
          "particles 2 and 4 rejected (4 listed twice): status %d, %zu rejected, keep %d%d%d%d%d",
          (int)st, rej, keep[0], keep[1], keep[2], keep[3], keep[4]);
    fc_edits_identity other = rice();
    snprintf(other.name, sizeof other.name, "gravel.png");
    memset(keep, 7, sizeof keep);
    st = fc_edits_apply(e, &other, keep, &rej, &err);
    CHECK(st == FC_OK && rej == 0 && keep[0] == 1 && keep[4] == 1,
          "an image without an entry keeps every particle: %d, %zu", (int)st, rej);
    fc_edits_free(e);
}

static void test_apply_refuses_another_segmentation(void)
{
    fc_status st;
    fc_error err = {{0}};
    fc_edits *e = parse(GOOD, &st, &err);
    unsigned char keep[6];
    fc_edits_identity id = rice();
    id.segmentation ^= 1;
    st = fc_edits_apply(e, &id, keep, NULL, &err);
    CHECK(st == FC_EINVAL && strstr(err.msg, "rice.jpg") && strstr(err.msg, "segmentation"),
          "another digest: %d '%s'", (int)st, err.msg);
    id = rice();
    id.particles = 6;
    st = fc_edits_apply(e, &id, keep, NULL, &err);
    CHECK(st == FC_EINVAL && strstr(err.msg, "another segmentation"),
          "another particle count: %d '%s'", (int)st, err.msg);
    fc_edits_free(e);
    e = parse("{\"feedcov_edits\":1,\"images\":[{\"name\":\"rice.jpg\",\"bytes\":190609,"
              "\"crc32\":\"47fe5c33\",\"particles\":5,\"segmentation\":\"61b17ae3\","
              "\"edits\":[{\"action\":\"reject\",\"particle\":6}]}]}",
              &st, &err);
    id = rice();
    st = e ? fc_edits_apply(e, &id, keep, NULL, &err) : st;
    CHECK(st == FC_EINVAL && strstr(err.msg, "particle 6 of 5"),
          "a particle the image has not: %d '%s'", (int)st, err.msg);
    fc_edits_free(e);
}

static void test_check_images_names_the_entry_of_no_input(void)
{
    fc_status st;
    fc_error err = {{0}};
    fc_edits *e = parse(GOOD, &st, &err);
    fc_edits_identity ids[2] = {rice(), rice()};
    snprintf(ids[1].name, sizeof ids[1].name, "other.png");
    ids[1].bytes = 10;
    ids[1].crc32 = 1;
    CHECK(fc_edits_check_images(e, ids, 2, &err) == FC_OK, "both entries are inputs: '%s'",
          err.msg);
    st = fc_edits_check_images(e, ids, 1, &err);
    CHECK(st == FC_EINVAL && strstr(err.msg, "other.png") && strstr(err.msg, "no such image"),
          "an entry of no input: %d '%s'", (int)st, err.msg);
    ids[1].crc32 = 2;
    st = fc_edits_check_images(e, ids, 2, &err);
    CHECK(st == FC_EINVAL && strstr(err.msg, "other.png") && strstr(err.msg, "another file"),
          "the same name, another file: %d '%s'", (int)st, err.msg);
    fc_edits_free(e);
}

static void test_parse_refuses_malformed_entries_naming_the_key(void)
{
    static const struct {
        const char *text, *want;
    } cases[] = {
        {"{\"feedcov_edits\": 1, \"images\": [", "not JSON"},
        {"[1, 2]", "not an edits file"},
        {"{\"feedcov_edits\": 2, \"images\": []}", "version 1"},
        {"{\"feedcov_edits\": 1}", "images: missing"},
        {"{\"feedcov_edits\": 1, \"images\": [{\"bytes\": 1}]}", "images[0].name: missing"},
        {"{\"feedcov_edits\": 1, \"images\": [{\"name\": \"a/b.png\"}]}", "images[0].name: not"},
        {"{\"feedcov_edits\": 1, \"images\": [{\"name\": \"a\", \"bytes\": 1.5}]}",
         "images[0].bytes"},
        {"{\"feedcov_edits\": 1, \"images\": [{\"name\": \"a\", \"bytes\": 1, \"particles\": 2, "
         "\"crc32\": \"12345\"}]}",
         "images[0].crc32: not 8 hexadecimal digits"},
        {"{\"feedcov_edits\": 1, \"images\": [{\"name\": \"a\", \"bytes\": 1, \"particles\": 2, "
         "\"crc32\": \"0000000g\"}]}",
         "images[0].crc32"},
        {"{\"feedcov_edits\": 1, \"images\": [{\"name\": \"a\", \"bytes\": 1, \"particles\": 2, "
         "\"crc32\": \"00000000\", \"segmentation\": \"00000000\"}]}",
         "images[0].edits: missing"},
        {"{\"feedcov_edits\": 1, \"images\": [{\"name\": \"a\", \"bytes\": 1, \"particles\": 2, "
         "\"crc32\": \"00000000\", \"segmentation\": \"00000000\", \"edits\": [{\"action\": "
         "\"merge\", \"particles\": [1, 2]}]}]}",
         "action \"merge\" is not one this version applies"},
        {"{\"feedcov_edits\": 1, \"images\": [{\"name\": \"a\", \"bytes\": 1, \"particles\": 2, "
         "\"crc32\": \"00000000\", \"segmentation\": \"00000000\", \"edits\": [{\"action\": "
         "\"reject\", \"particle\": 0}]}]}",
         "images[0].edits[0].particle: not a particle id"},
        {"{\"feedcov_edits\": 1, \"images\": [{\"name\": \"a\", \"bytes\": 1, \"particles\": 2, "
         "\"crc32\": \"00000000\", \"segmentation\": \"00000000\", \"edits\": [{\"action\": "
         "\"reject\"}]}]}",
         "images[0].edits[0].particle: missing"},
        {"{\"feedcov_edits\": 1, \"images\": [{\"name\": \"a\", \"bytes\": 1, \"particles\": 2, "
         "\"crc32\": \"00000000\", \"segmentation\": \"00000000\", \"edits\": []}, {\"name\": "
         "\"a\", \"bytes\": 1, \"particles\": 3, \"crc32\": \"00000000\", \"segmentation\": "
         "\"00000001\", \"edits\": []}]}",
         "images[0] and images[1]: one image"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        fc_status st;
        fc_error err = {{0}};
        fc_edits *e = parse(cases[i].text, &st, &err);
        CHECK(st == FC_EFORMAT && !e && strstr(err.msg, "e.json") && strstr(err.msg, cases[i].want),
              "case %zu: status %d, '%s' (want FC_EFORMAT, '%s')", i, (int)st, err.msg,
              cases[i].want);
        fc_edits_free(e);
    }
    /* the text need not end in NUL: the length is the end */
    fc_edits *e = NULL;
    fc_error err = {{0}};
    fc_status st = fc_edits_parse("{\"feedcov_edits\":1,\"images\":[]}xx", 32, "e.json", &e, &err);
    CHECK(st == FC_OK && fc_edits_image_count(e) == 0, "a text of given length: %d '%s'", (int)st,
          err.msg);
    fc_edits_free(e);
}

/* CRC-32 check values computed with Python's zlib.crc32: b"123456789" (the standard check
 * value cbf43926) and the little-endian bytes of 1.0, -2.5, 0.1. */
static void test_identity_and_digest_are_zlib_crc32(void)
{
    char path[] = "/tmp/fc_test_edits_XXXXXX";
    int fd = mkstemp(path);
    CHECK(fd >= 0 && write(fd, "123456789", 9) == 9, "temporary file");
    if (fd >= 0)
        close(fd);
    fc_edits_identity id;
    fc_error err = {{0}};
    fc_status st = fc_edits_identify_file(path, &id, &err);
    CHECK(st == FC_OK && id.bytes == 9 && id.crc32 == 0xcbf43926u && strstr(path, id.name),
          "file identity: %d, %llu bytes, %08x, name '%s'", (int)st, (unsigned long long)id.bytes,
          id.crc32, id.name);
    unlink(path);
    st = fc_edits_identify_file(path, &id, &err);
    CHECK(st == FC_EIO && strstr(err.msg, path), "a missing file: %d '%s'", (int)st, err.msg);
    const double v[3] = {1.0, -2.5, 0.1};
    CHECK(fc_edits_digest(v, 3) == 0x191a0f28u, "digest %08x (want 191a0f28)",
          fc_edits_digest(v, 3));
    double w[3] = {1.0, -2.5, nextafter(0.1, 1.0)};
    CHECK(fc_edits_digest(w, 3) != fc_edits_digest(v, 3), "one ulp changes the digest");
}

int main(void)
{
    test_apply_rejects_the_listed_particles_once();
    test_apply_refuses_another_segmentation();
    test_check_images_names_the_entry_of_no_input();
    test_parse_refuses_malformed_entries_naming_the_key();
    test_identity_and_digest_are_zlib_crc32();
    return fc_test_summary("test_edits");
}
