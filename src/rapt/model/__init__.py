"""The checked model of a RAPT program."""
from rapt.vocabulary import ActionKind, FeatureKind, RelationKind
from rapt.model.amounts import Amount, AmountUse
from rapt.model.model import Action, Body, Feature, FeatureRef, Model, Relation, Situation, ToleranceDecl

__all__ = [
    "ActionKind", "FeatureKind", "RelationKind",
    "Action", "Amount", "AmountUse", "Body", "Feature", "FeatureRef", "Model", "Relation", "Situation",
    "ToleranceDecl",
]
