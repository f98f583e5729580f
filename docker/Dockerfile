# pronk component images (Debian bookworm). One build, one image target per component:
#
#   docker build -f docker/Dockerfile --target planner   -t pronk/planner   .
#   docker build -f docker/Dockerfile --target learner   -t pronk/learner   .
#   docker build -f docker/Dockerfile --target sim       -t pronk/sim       .
#   docker build -f docker/Dockerfile --target hw_bridge -t pronk/hw_bridge .
#   docker build -f docker/Dockerfile --target tools     -t pronk/tools     .
#
# BASE defaults to the official debian:bookworm image; on machines without a registry pass a
# local bookworm image made with debootstrap (see docker/check_images.sh):
#   podman build --isolation chroot --build-arg BASE=localhost/debian:bookworm ...
ARG BASE=debian:bookworm

# --- deps: every Debian package, installed by the same script as the README's quick start ------
FROM ${BASE} AS deps
ENV DEBIAN_FRONTEND=noninteractive
COPY scripts/install_deps.sh /opt/pronk/scripts/install_deps.sh
RUN bash /opt/pronk/scripts/install_deps.sh \
 && apt-get clean && rm -rf /var/lib/apt/lists/*

# --- build: configure and build the whole project once ------------------------------------------
FROM deps AS build
WORKDIR /src
COPY . /src
ARG JOBS=2
# COMPONENTS: optional subset (e.g. "common;idl;tools") for quicker checks; empty = everything.
ARG COMPONENTS=""
# Extra CMake options; the default builds the simulator's DDS node (pronk-sim-node) too.
ARG CMAKE_ARGS="-DPRONK_SIM_BUILD_NODE=ON"
RUN rm -rf /src/build* \
 && cmake -S /src -B /src/build -G Ninja -DCMAKE_BUILD_TYPE=Release ${COMPONENTS:+"-DPRONK_COMPONENTS=${COMPONENTS}"} ${CMAKE_ARGS} \
 && cmake --build /src/build -j "${JOBS}" \
 && mkdir -p /opt/pronk \
 && cp -a /src/build/bin /src/build/lib /opt/pronk/ \
 && mkdir -p /opt/pronk/share && cp -a /src/config /opt/pronk/share/config \
 && if [ -d /src/build/share ]; then cp -a /src/build/share/. /opt/pronk/share/; fi

# --- runtime: the dependency layer plus the build outputs (no sources, no build tree) -----------
FROM deps AS runtime
COPY --from=build /opt/pronk /opt/pronk
# Data files the executables find at their compiled-in source paths (/src/<component>/...): the
# sim's URDF models and default config, the planner/learner/hw_bridge configs, the plotting
# scripts. Only these, not the C++ sources.
COPY --from=build /src/config /src/config
COPY --from=build /src/sim/config /src/sim/config
COPY --from=build /src/sim/models /src/sim/models
COPY --from=build /src/sim/scripts /src/sim/scripts
COPY --from=build /src/planner/config /src/planner/config
COPY --from=build /src/planner/scripts /src/planner/scripts
COPY --from=build /src/learner/config /src/learner/config
COPY --from=build /src/learner/scripts /src/learner/scripts
COPY --from=build /src/hw_bridge/config /src/hw_bridge/config
ENV PATH=/opt/pronk/bin:${PATH} \
    LD_LIBRARY_PATH=/opt/pronk/lib \
    ROS_DOMAIN_ID=0
WORKDIR /data

# --- one target per component; the entrypoint is the component executable ----------------------
FROM runtime AS planner
ENTRYPOINT ["/opt/pronk/bin/pronk-plan"]

FROM runtime AS learner
ENTRYPOINT ["/opt/pronk/bin/pronk-learn"]

FROM runtime AS sim
ENTRYPOINT ["/opt/pronk/bin/pronk-sim"]

FROM runtime AS hw_bridge
ENTRYPOINT ["/opt/pronk/bin/pronk-hw-bridge"]

# tools: the `pronk` dispatcher (record, replay, bag info, launch, topic, ...)
FROM runtime AS tools
ENTRYPOINT ["/opt/pronk/bin/pronk"]
CMD ["--help"]
