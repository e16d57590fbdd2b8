# The runtime image: numpy + onnxruntime + FastAPI, no torch. The steps are those of scripts/serve.sh:
# a virtual environment, the project installed into it with its runtime dependencies only, `sewingldm serve`.
#   docker build -f docker/Dockerfile -t sewingldm-serve .
#   docker run -p 8000:8000 -e WORKERS=2 sewingldm-serve
FROM python:3.11-slim

ENV PYTHONDONTWRITEBYTECODE=1 PYTHONUNBUFFERED=1 PIP_NO_CACHE_DIR=1 PIP_DISABLE_PIP_VERSION_CHECK=1
RUN useradd --create-home --uid 10001 --shell /usr/sbin/nologin sewingldm
WORKDIR /app

COPY pyproject.toml README.md ./
COPY service ./service
COPY model_export ./model_export
RUN python -m venv /app/.venv \
 && /app/.venv/bin/python -m pip install -q --upgrade pip \
 && /app/.venv/bin/python -m pip install -q . \
 && ! /app/.venv/bin/python -c "import torch" 2>/dev/null

ENV PATH=/app/.venv/bin:$PATH HOST=0.0.0.0 PORT=8000 WORKERS=1
USER sewingldm
EXPOSE 8000
HEALTHCHECK --interval=15s --timeout=3s --start-period=30s --retries=3 \
  CMD ["python", "-c", "import os, urllib.request; urllib.request.urlopen('http://127.0.0.1:%s/livez' % os.environ.get('PORT', '8000'), timeout=2)"]
CMD ["sewingldm", "serve"]
