# The one image every service of docker/compose.yaml runs: the project built as natively (scripts/setup.sh for
# the Debian packages, scripts/build.sh for the CMake Release build), the source kept at /src (the orchestrator
# finds tools/report.py and the scenarios through the source folder compiled into it), binaries in
# /src/build/bin, on the PATH.
#
#   docker build -f docker/Dockerfile -t neuroloco:latest .      (from the repository's root; see docker/README.md)
#
# The base is debian:bookworm: the public image where a registry is reachable, or the one that
# docker/make_base_image.sh makes locally with debootstrap (it never needs a pull: do not pass --pull).
ARG BASE_IMAGE=debian:bookworm
FROM ${BASE_IMAGE}

# The tests are not built into the image by default (the image runs experiments, and they would lengthen its
# build); --build-arg NEUROLOCO_BUILD_TESTS=ON builds them too, for `ctest --test-dir /src/build`.
ARG NEUROLOCO_BUILD_TESTS=OFF

ENV DEBIAN_FRONTEND=noninteractive \
    PATH=/src/build/bin:/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin \
    MPLCONFIGDIR=/tmp/matplotlib

# The dependencies first, from the project's own list: this layer is rebuilt only when setup.sh changes.
COPY scripts/setup.sh /src/scripts/setup.sh
RUN NEUROLOCO_NO_BROWSER=1 bash /src/scripts/setup.sh && rm -rf /var/lib/apt/lists/*

COPY . /src
WORKDIR /src
# scripts/build.sh is the native build (Release, warnings as errors); the cache entry set before it only
# chooses whether the tests are built. The object files are dropped afterwards: the image keeps the binaries.
RUN cmake -S . -B build -DNEUROLOCO_BUILD_TESTS=${NEUROLOCO_BUILD_TESTS} >/dev/null \
 && bash scripts/build.sh \
 && find build -name '*.o' -delete \
 && orchestrator --help >/dev/null

CMD ["orchestrator", "--help"]
