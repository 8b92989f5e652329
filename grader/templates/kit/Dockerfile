# PrairieLearn external grader for shadergrade. Build with `docker build -t shadergrade-grader .`
# and set "entrypoint": "/grader/entrypoint.sh" in the question's info.json.
# Debian 12, as the bundled binary was built against its glibc.
FROM debian:12-slim
RUN apt-get update && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends {{ packages }} && rm -rf /var/lib/apt/lists/*
COPY bin/grade /grader/bin/grade
COPY grader /grader/grader
COPY entrypoint.sh /grader/entrypoint.sh
RUN chmod +x /grader/bin/grade /grader/entrypoint.sh
