"""The checked model of a RAPT program."""
from rapt.model.kinds import RELATION_SPECS, ActionKind, FeatureKind, RelationKind
from rapt.model.model import Action, Body, Feature, FeatureRef, Model, Relation, Situation

__all__ = [
    "RELATION_SPECS", "ActionKind", "FeatureKind", "RelationKind",
    "Action", "Body", "Feature", "FeatureRef", "Model", "Relation", "Situation",
]
