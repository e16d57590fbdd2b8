# The runtime image: numpy + onnxruntime + FastAPI, no torch.
FROM python:3.11-slim
WORKDIR /app
COPY pyproject.toml README.md ./
COPY service ./service
COPY model_export ./model_export
RUN pip install --no-cache-dir .
ENV HOST=0.0.0.0 PORT=8000 WORKERS=1
EXPOSE 8000
CMD ["sh", "-c", "uvicorn service.app:app --host $HOST --port $PORT --workers $WORKERS"]
