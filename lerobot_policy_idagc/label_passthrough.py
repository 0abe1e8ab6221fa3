"""Keep training labels (`intent.*`) alive through LeRobot's processor pipelines.

A PolicyProcessorPipeline turns a batch into a transition and back; only
`observation.*`, `action`, `*_is_pad` and a fixed tuple of complementary keys
(`lerobot.processor.converters._COMPLEMENTARY_KEYS`) survive, so every other
dataset key is silently dropped before `policy.forward`. LeRobot offers no hook for
extra keys (a saved pipeline is always reloaded with the default converters), so
the label keys are appended to that tuple. They then travel as complementary data:
moved to the device, never normalized.
"""

from lerobot.processor import converters


def keep_keys_through_processors(keys: list[str]) -> None:
    missing = tuple(k for k in keys if k not in converters._COMPLEMENTARY_KEYS)
    if missing:
        converters._COMPLEMENTARY_KEYS = (*converters._COMPLEMENTARY_KEYS, *missing)
