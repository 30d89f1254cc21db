from glob import glob

from setuptools import find_packages, setup

package_name = 'grasp_learner'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
        ('share/' + package_name + '/config', glob('config/*.yaml')),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='Grasp cell developers',
    maintainer_email='cell@example.org',
    description='Self-valuation, the orientation and position learners (Sarsa over B-splines) '
    'and their store.',
    license='Apache-2.0',
    tests_require=['pytest'],
    entry_points={
        'console_scripts': [
            'orientation_learner = grasp_learner.orientation_learner:main',
            'position_learner = grasp_learner.position_learner:main',
            'self_valuation = grasp_learner.self_valuation:main',
            'grasp_supervisor = grasp_learner.grasp_supervisor:main',
            'kamon_learner = grasp_learner.kamon_learner:main',
        ],
    },
)
